/**
 * The render-hair vertex shader: blends a hair's four sim guides on the GPU
 * (algorithms.md §6.3, the same formula as kernel_interpolation.rs):
 *   p(t) = x_h + Σ_k w_k · Q(n_k → n_h) · (G_k(t) − G_k(0))
 * with the root x_h and normal n_h rebuilt from the scalp textures and the
 * hair's triangle + barycentrics, and G_k(t) sampled by curve parameter t so
 * "points per hair" is a free level-of-detail choice.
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
uniform vec3 uColor;
uniform vec3 uLightDir;

in uint aTri;
in vec2 aUv;
in uvec4 aGuides;
in vec4 aWeights;

out vec3 vColor;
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
  for (int k = 0; k < 4; k++) {
    float w = aWeights[k];
    if (w <= 0.0) continue;
    int g = uGuideBase + int(aGuides[k]);
    vec4 info = texelFetch(uGuideInfo, lin(g), 0);
    float f = t * (info.w - 1.0);
    int i0 = int(floor(f));
    int i1 = min(i0 + 1, int(info.w) - 1);
    vec3 root = guidePoint(g, 0);
    vec3 q = mix(guidePoint(g, i0), guidePoint(g, i1), f - float(i0));
    p += w * rotCapped(info.xyz, n, q - root);
  }
  vec4 mv = modelViewMatrix * vec4(p, 1.0);
  gl_Position = projectionMatrix * mv;
  float shade = 0.45 + 0.55 * max(dot(n, normalize(uLightDir)), 0.0);
  float vary = 0.82 + 0.36 * hash(uint(gl_InstanceID) * 2654435761u + uint(uGuideBase));
  vColor = uColor * shade * vary * (0.55 + 0.6 * t);
#ifdef PICK
  vId = uint(gl_InstanceID);
#endif
}
`;

const fragmentShader = /* glsl */ `
precision highp float;
in vec3 vColor;
layout(location = 0) out highp vec4 outColor;
void main() { outColor = linearToOutputTexel(vec4(vColor, 1.0)); }
`;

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

/** The render-hair material; with `pickCode` the id-buffer variant used for picking. */
export function createRenderHairMaterial(tex: GroomTextures, guideBase: number, color: THREE.Color, pickCode?: number): THREE.ShaderMaterial {
  const pick = pickCode !== undefined;
  return new THREE.ShaderMaterial({
    glslVersion: THREE.GLSL3,
    vertexShader,
    fragmentShader: pick ? pickFragmentShader : fragmentShader,
    defines: pick ? { PICK: 1 } : {},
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
      uColor: { value: color },
      uLightDir: { value: new THREE.Vector3(0.4, 1.0, 0.8) },
      uPickCode: { value: pickCode ?? 0 },
    },
  });
}
