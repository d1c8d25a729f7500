//! Native figures beside the wasm benchmark (bench/render-hairs.mjs):
//! demo generation and render-hair scatter + binding at production scale.
//!   cargo bench -p tuft-core --bench render_hairs
use criterion::{criterion_group, criterion_main, Criterion};
use tuft_core::demo::{generate, DemoParams};
use tuft_core::progress::NoProgress;
use tuft_core::render_hairs;

fn bench(c: &mut Criterion) {
    let groom = generate(&DemoParams::default(), &mut NoProgress).expect("demo");
    let mut g = c.benchmark_group("production");
    g.sample_size(10);
    g.bench_function("demo_generate_12k_guides", |b| {
        b.iter(|| generate(&DemoParams::default(), &mut NoProgress).expect("demo"))
    });
    g.bench_function("scatter_bind_2M_render_hairs", |b| {
        b.iter(|| render_hairs::build(&groom, 2_000_000, 1, &mut NoProgress).expect("render hairs"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
