/**
 * The render-hair vertex shader: blends a hair's four sim guides on the GPU
 * (algorithms.md §6.3, the same formula as kernel_interpolation.rs):
 *   p(t) = x_h + Σ_k w_k · Q(n_k → n_h) · (G_k(t) − G_k(0))
 * with the root x_h and normal n_h rebuilt from the scalp textures and the
 * hair's triangle + barycentrics, and G_k(t) sampled by curve parameter t so
 * "points per hair" is a free level-of-detail choice.
 *
 * Shading (the fragment shader, in view space): Kajiya–Kay strand lighting — diffuse sin(T, L)
 * and two specular lobes sin(T', H)^e along tangents shifted toward the root normal (a white
 * primary, a secondary tinted by the hair) — per-layer base and tip colours, a cheap
 * self-shadowing term (darker toward the root, more so where the layer is dense), and width
 * tapering root to tip as coverage (alpha: a one-pixel line covers less of its pixel toward the
 * tip). A light rig of up to three lights (`LIGHT_RIGS`); the flat rig turns lighting off, at full
 * width, for counting hairs.
 */
import * as THREE from 'three';
import { LINEAR_WIDTH, type GroomTextures } from './GroomTextures.js';

const vertexShader = /* glsl */ `
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D uGuidePoints;
uniform sampler2D uGuideInfo;
uniform sampler2D uScalpPositions;
uniform sampler2D uScalpNormals;
uniform sampler2D uScalpTriangles;
uniform int uGuideBase;
uniform int uStride;
uniform int uGuidesPerRow;
uniform vec2 uTurnCap;
uniform vec3 uBase;
uniform vec3 uTip;

in uint aTri;
in vec2 aUv;
in uvec4 aGuides;
in vec4 aWeights;

out vec3 vColor;
out vec3 vTangent;
out vec3 vNormal;
out vec3 vView;
out float vT;
#ifdef PICK
flat out uint vId;
#endif

const int W = ${LINEAR_WIDTH};

ivec2 lin(int i) { return ivec2(i % W, i / W); }

vec3 guidePoint(int g, int i) {
  int row = g / uGuidesPerRow;
  int col = (g - row * uGuidesPerRow) * uStride + i;
  return texelFetch(uGuidePoints, ivec2(col, row), 0).xyz;
}

// Minimal rotation taking unit a to unit b, applied to x.
vec3 rotMinArc(vec3 a, vec3 b, vec3 x) {
  vec3 v = cross(a, b);
  float c = dot(a, b);
  if (c < -0.9999) return x;
  return x * c + cross(v, x) + v * (dot(v, x) / (1.0 + c));
}

// rotMinArc from a towards b by at most the core's cap (uTurnCap: cos, sin),
// as kernel_interpolation::rotate_capped.
vec3 rotCapped(vec3 a, vec3 b, vec3 x) {
  float c = dot(a, b);
  if (c >= uTurnCap.x) return rotMinArc(a, b, x);
  vec3 u = b - a * c;
  float l = length(u);
  u = l > 1e-6 ? u / l : normalize(cross(a, abs(a.x) > 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  return rotMinArc(a, a * uTurnCap.x + u * uTurnCap.y, x);
}

float hash(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return float(x) / 4294967295.0;
}

void main() {
  float t = position.x;
  vec3 tri = texelFetch(uScalpTriangles, lin(int(aTri)), 0).xyz;
  ivec3 v = ivec3(tri + 0.5);
  float w0 = 1.0 - aUv.x - aUv.y;
  vec3 x = w0 * texelFetch(uScalpPositions, lin(v.x), 0).xyz
         + aUv.x * texelFetch(uScalpPositions, lin(v.y), 0).xyz
         + aUv.y * texelFetch(uScalpPositions, lin(v.z), 0).xyz;
  vec3 n = normalize(w0 * texelFetch(uScalpNormals, lin(v.x), 0).xyz
         + aUv.x * texelFetch(uScalpNormals, lin(v.y), 0).xyz
         + aUv.y * texelFetch(uScalpNormals, lin(v.z), 0).xyz);
  vec3 p = x;
  vec3 tangent = vec3(0.0);
  for (int k = 0; k < 4; k++) {
    float w = aWeights[k];
    if (w <= 0.0) continue;
    int g = uGuideBase + int(aGuides[k]);
    vec4 info = texelFetch(uGuideInfo, lin(g), 0);
    float f = t * (info.w - 1.0);
    int i0 = int(floor(f));
    int i1 = min(i0 + 1, int(info.w) - 1);
    vec3 root = guidePoint(g, 0);
    vec3 g0 = guidePoint(g, i0);
    vec3 g1 = guidePoint(g, i1);
    vec3 q = mix(g0, g1, f - float(i0));
    p += w * rotCapped(info.xyz, n, q - root);
    // The strand's direction: the guides' segment there, turned as their offsets are.
    vec3 seg = i1 > i0 ? g1 - g0 : g0 - guidePoint(g, max(i0 - 1, 0));
    tangent += w * rotCapped(info.xyz, n, seg);
  }
  vec4 mv = modelViewMatrix * vec4(p, 1.0);
  gl_Position = projectionMatrix * mv;
  float vary = 0.82 + 0.36 * hash(uint(gl_InstanceID) * 2654435761u + uint(uGuideBase));
  vColor = mix(uBase, uTip, t) * vary;
  vTangent = normalMatrix * (length(tangent) > 1e-12 ? tangent : n);
  vNormal = normalMatrix * n;
  vView = -mv.xyz;
  vT = t;
#ifdef PICK
  vId = uint(gl_InstanceID);
#endif
}
`;

const fragmentShader = /* glsl */ `
precision highp float;
in vec3 vColor;
in vec3 vTangent;
in vec3 vNormal;
in vec3 vView;
in float vT;
uniform int uLit;
uniform vec3 uAmbient;
uniform vec3 uLightDirs[3];
uniform vec3 uLightColors[3];
/** Self-shadowing: how dark the root is (0 = none), scaled up where the layer is dense. */
uniform float uRootShadow;
/** Coverage at the tip (width tapering; 1 = none). */
uniform float uTipWidth;
layout(location = 0) out highp vec4 outColor;

float sinBetween(vec3 t, vec3 d) {
  float c = dot(t, d);
  return sqrt(max(0.0, 1.0 - c * c));
}

void main() {
  // Width tapering as coverage: a one-pixel line covers less of its pixel toward the tip.
  float cover = mix(1.0, uTipWidth, vT * vT);
  if (uLit == 0) {
    outColor = linearToOutputTexel(vec4(vColor, cover));
    return;
  }
  vec3 T = normalize(vTangent);
  vec3 N = normalize(vNormal);
  vec3 V = normalize(vView);
  float occ = 1.0 - uRootShadow * (1.0 - smoothstep(0.0, 0.85, vT));
  vec3 c = uAmbient * vColor * occ;
  for (int i = 0; i < 3; i++) {
    vec3 L = normalize(uLightDirs[i]);
    vec3 H = normalize(L + V);
    // Light from behind the skin reaches the strand less (a soft terminator on the root normal).
    float face = clamp(0.5 + 0.5 * dot(N, L), 0.15, 1.0);
    float diffuse = sinBetween(T, L);
    float s1 = pow(sinBetween(normalize(T - 0.12 * N), H), 90.0);
    float s2 = pow(sinBetween(normalize(T + 0.18 * N), H), 22.0);
    c += uLightColors[i] * face * occ * (vColor * diffuse * 0.8 + vec3(0.08) * s1 + vColor * 0.35 * s2);
  }
  outColor = linearToOutputTexel(vec4(c, cover));
}
`;

/** A light rig: ambient and up to three directional lights, in view space (so the look holds as the camera orbits). */
export interface LightRig {
  lit: boolean;
  ambient: number;
  lights: { dir: [number, number, number]; color: [number, number, number] }[];
  rootShadow: number;
  tipWidth: number;
}

export type LightPreset = 'studio' | 'rim' | 'flat';

/** The presets: a studio key/fill/rim, a back-lit rim rig for silhouettes and flyaways, and flat (no lighting, full width) for counting hairs. */
export const LIGHT_RIGS: Record<LightPreset, LightRig> = {
  studio: {
    lit: true,
    ambient: 0.22,
    lights: [
      { dir: [0.55, 0.6, 0.6], color: [1.15, 1.1, 1.02] },
      { dir: [-0.7, 0.15, 0.45], color: [0.32, 0.36, 0.45] },
      { dir: [0.1, 0.45, -0.9], color: [0.7, 0.72, 0.8] },
    ],
    rootShadow: 0.6,
    tipWidth: 0.35,
  },
  rim: {
    lit: true,
    ambient: 0.12,
    lights: [
      { dir: [0.75, 0.3, -0.6], color: [1.4, 1.3, 1.15] },
      { dir: [-0.75, 0.3, -0.6], color: [1.0, 1.05, 1.25] },
      { dir: [0.0, 0.3, 1.0], color: [0.22, 0.22, 0.24] },
    ],
    rootShadow: 0.55,
    tipWidth: 0.35,
  },
  flat: { lit: false, ambient: 1, lights: [], rootShadow: 0, tipWidth: 1 },
};

/** Sets a material's light rig uniforms (every render-hair material of a view shares the rig). */
export function applyLightRig(m: THREE.ShaderMaterial, rig: LightRig, density = 1): void {
  const u = m.uniforms;
  u.uLit.value = rig.lit ? 1 : 0;
  u.uAmbient.value.setScalar(rig.ambient);
  for (let i = 0; i < 3; i++) {
    const l = rig.lights[i];
    (u.uLightDirs.value as THREE.Vector3[])[i].set(...(l?.dir ?? [0, 0, 1]));
    (u.uLightColors.value as THREE.Vector3[])[i].set(...(l?.color ?? [0, 0, 0]));
  }
  // Denser layers shadow their roots more (clumps and partings read), within [0, 0.85].
  u.uRootShadow.value = Math.min(0.85, rig.rootShadow * (0.75 + 0.25 * Math.min(2, density)));
  u.uTipWidth.value = rig.tipWidth;
}

/** Writes a curve id (24 bits) and a kind/layer code (8 bits) as RGBA8; see GpuPicker. */
export const pickFragmentShader = /* glsl */ `
precision highp float;
precision highp int;
flat in uint vId;
uniform float uPickCode;
layout(location = 0) out highp vec4 outColor;
void main() {
  outColor = vec4(float(vId & 255u), float((vId >> 8) & 255u), float((vId >> 16) & 255u), uPickCode) / 255.0;
}
`;

/** A layer's base (root) and tip colours from its display colour: darker roots, lighter tips. */
export function strandColors(color: THREE.Color): { base: THREE.Color; tip: THREE.Color } {
  return { base: color.clone().multiplyScalar(0.55), tip: color.clone().lerp(new THREE.Color(1, 1, 1), 0.06) };
}

/**
 * The render-hair material (`color`: the layer's; `tip` its tip colour, default from `color`;
 * `rig` the light rig, default studio); with `pickCode` the id-buffer variant used for picking.
 */
export function createRenderHairMaterial(
  tex: GroomTextures,
  guideBase: number,
  color: THREE.Color,
  pickCode?: number,
  rig: LightRig = LIGHT_RIGS.studio,
  tip?: THREE.Color,
): THREE.ShaderMaterial {
  const pick = pickCode !== undefined;
  const c = tip ? { base: color, tip } : strandColors(color);
  const m = new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader,
    fragmentShader: pick ? pickFragmentShader : fragmentShader,
    defines: pick ? { PICK: 1 } : {},
    // Tapered tips blend over what is behind them (depth still written: hair is mostly opaque).
    transparent: !pick,
    uniforms: {
      uGuidePoints: { value: tex.guidePoints },
      uGuideInfo: { value: tex.guideInfo },
      uScalpPositions: { value: tex.scalpPositions },
      uScalpNormals: { value: tex.scalpNormals },
      uScalpTriangles: { value: tex.scalpTriangles },
      uGuideBase: { value: guideBase },
      uTurnCap: { value: tex.turnCap },
      uStride: { value: tex.stride },
      uGuidesPerRow: { value: tex.guidesPerRow },
      uBase: { value: c.base },
      uTip: { value: c.tip },
      uLit: { value: 1 },
      uAmbient: { value: new THREE.Vector3() },
      uLightDirs: { value: [new THREE.Vector3(), new THREE.Vector3(), new THREE.Vector3()] },
      uLightColors: { value: [new THREE.Vector3(), new THREE.Vector3(), new THREE.Vector3()] },
      uRootShadow: { value: 0 },
      uTipWidth: { value: 1 },
      uPickCode: { value: pickCode ?? 0 },
    },
  });
  applyLightRig(m, rig);
  return m;
}
