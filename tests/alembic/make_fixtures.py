"""Writes the Alembic fixtures the Rust tests read, with PyAlembic (PyPI's
`alembic3d` wheel), so Tuft's Ogawa reader is tested on files the Alembic
library itself wrote. The files are small and committed: the core's tests do
not need Python.

usage: python3 tests/alembic/make_fixtures.py   (writes tests/fixtures/alembic/)

Each file's expected content (world-space points per curves object, counts,
widths, time samples) is computed here with Imath and written beside it as
NAME.json, so the Rust tests compare against Alembic's own transform maths.
"""
import json
import math
import os

import imath
from alembic3d import Abc, AbcCoreAbstract, AbcGeom

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "fixtures", "alembic")


def strands(n, pts_of, base=(0.0, 0.0, 0.0), jitter=0.0, t=0.0):
    """n strands; strand i has pts_of(i) points rising along +y."""
    pos, counts = [], []
    for i in range(n):
        k = pts_of(i)
        counts.append(k)
        x = base[0] + 0.1 * i
        z = base[2] + 0.05 * (i % 3)
        for j in range(k):
            s = j / max(1, k - 1)
            pos.append((x + jitter * math.sin(3 * s + t), base[1] + 0.5 * s, z + 0.02 * s * s))
    return pos, counts


def v3(pos):
    a = imath.V3fArray(len(pos))
    for i, p in enumerate(pos):
        a[i] = imath.V3f(*p)
    return a


def i32(vals):
    a = imath.IntArray(len(vals))
    for i, v in enumerate(vals):
        a[i] = v
    return a


def f32(vals):
    a = imath.FloatArray(len(vals))
    for i, v in enumerate(vals):
        a[i] = v
    return a


def world(obj, t):
    """World matrix of obj at time t (Alembic's row-vector convention)."""
    m = imath.M44d()
    o = obj
    chain = []
    while o.valid() and o.getParent().valid():
        if AbcGeom.IXform.matches(o.getHeader()):
            chain.append(AbcGeom.IXform(o, Abc.WrapExistingFlag.kWrapExisting))
        o = o.getParent()
    for x in chain:  # leaf to root
        s = x.getSchema()
        sel = Abc.ISampleSelector(t)
        xs = s.getValue(sel)
        m = m * xs.getMatrix()
        if not xs.getInheritsXforms():
            break
    return m


def expected(path):
    """What a reader must find: per ICurves, world-space P per sample."""
    arch = Abc.IArchive(path)
    out = []

    def walk(o):
        for c in o.children:
            if AbcGeom.ICurves.matches(c.getHeader()):
                cur = AbcGeom.ICurves(c, Abc.WrapExistingFlag.kWrapExisting)
                s = cur.getSchema()
                ts = s.getTimeSampling()
                n = s.getNumSamples()
                samples = []
                for k in range(n):
                    t = ts.getSampleTime(k)
                    v = s.getValue(Abc.ISampleSelector(t))
                    m = world(c, t)
                    pts = []
                    for p in v.getPositions():
                        q = imath.V3d(p[0], p[1], p[2]) * m
                        pts += [round(q[0], 7), round(q[1], 7), round(q[2], 7)]
                    samples.append({"time": t, "points": pts})
                v0 = s.getValue(Abc.ISampleSelector(0))
                w = s.getWidthsParam()
                widths = None
                if w.valid():
                    ws = w.getExpandedValue(Abc.ISampleSelector(0)).getVals()
                    widths = [float(x) for x in ws]
                out.append({
                    "path": c.getFullName(),
                    "counts": [int(x) for x in v0.getCurvesNumVertices()],
                    "type": str(v0.getType()),
                    "basis": str(v0.getBasis()),
                    "wrap": str(v0.getWrap()),
                    "widths": widths,
                    "samples": samples,
                })
            walk(c)

    walk(arch.getTop())
    with open(path[:-4] + ".json", "w") as f:
        json.dump(out, f)


def xform(parent, name, ops, t=None, inherits=True):
    x = AbcGeom.OXform(parent, name) if t is None else AbcGeom.OXform(parent, name, t)
    return x


def static_houdini_like(path):
    """Two curves objects under nested transforms, widths per vertex, 2 to 9
    points per strand, one object with a constant width and cubic b-spline."""
    arch = Abc.OArchive(path)
    top = arch.getTop()
    head = AbcGeom.OXform(top, "head")
    xs = AbcGeom.XformSample()
    xs.setTranslation(imath.V3d(1.0, 2.0, -0.5))
    xs.setRotation(imath.V3d(0, 1, 0), 30.0)
    xs.setScale(imath.V3d(2.0, 2.0, 2.0))
    head.getSchema().set(xs)
    hair = AbcGeom.OCurves(head, "hair")
    pos, counts = strands(7, lambda i: 2 + i, jitter=0.01)
    w = AbcGeom.OFloatGeomParamSample(f32([0.01 + 0.001 * i for i in range(len(pos))]), AbcGeom.GeometryScope.kVertexScope)
    hair.getSchema().set(AbcGeom.OCurvesSchemaSample(v3(pos), i32(counts), AbcGeom.CurveType.kLinear,
                                                     AbcGeom.CurvePeriodicity.kNonPeriodic, w))
    brows = AbcGeom.OXform(head, "brows")
    bs = AbcGeom.XformSample()
    bs.setMatrix(imath.M44d((1, 0, 0, 0), (0, 0, 1, 0), (0, -1, 0, 0), (0.25, 0.5, 0.75, 1)))
    brows.getSchema().set(bs)
    bc = AbcGeom.OCurves(brows, "brow_curves")
    pos, counts = strands(4, lambda i: 4, base=(0.0, 1.0, 0.0))
    cw = AbcGeom.OFloatGeomParamSample(f32([0.02]), AbcGeom.GeometryScope.kConstantScope)
    bc.getSchema().set(AbcGeom.OCurvesSchemaSample(v3(pos), i32(counts), AbcGeom.CurveType.kCubic,
                                                   AbcGeom.CurvePeriodicity.kNonPeriodic, cw,
                                                   AbcGeom.OV2fGeomParamSample(), AbcGeom.ON3fGeomParamSample(),
                                                   AbcGeom.BasisType.kBsplineBasis))
    # The scalp: a 4 x 4 grid under the head, faces clockwise (Alembic's winding).
    mesh = AbcGeom.OPolyMesh(head, "scalp")
    n = 4
    pts = [(i / n - 0.5, 0.0, j / n - 0.5) for j in range(n + 1) for i in range(n + 1)]
    idx, cnt = [], []
    for j in range(n):
        for i in range(n):
            v = j * (n + 1) + i
            idx += [v, v + 1, v + n + 2, v + n + 1]
            cnt.append(4)
    mesh.getSchema().set(AbcGeom.OPolyMeshSchemaSample(v3(pts), i32(idx), i32(cnt)))
    del arch


def animated(path):
    """Curves with 3 time samples (24 fps) under an animated transform, and a
    still curves object at the top."""
    arch = Abc.OArchive(path)
    ts = AbcCoreAbstract.TimeSampling(1.0 / 24.0, 1.0)
    tsi = arch.addTimeSampling(ts)
    top = arch.getTop()
    rig = AbcGeom.OXform(top, "rig", tsi)
    for k in range(3):
        xs = AbcGeom.XformSample()
        xs.setTranslation(imath.V3d(0.1 * k, 0.0, 0.0))
        xs.setRotation(imath.V3d(1, 0, 0), 10.0 * k)
        rig.getSchema().set(xs)
    fur = AbcGeom.OCurves(rig, "fur", tsi)
    for k in range(3):
        pos, counts = strands(5, lambda i: 6, jitter=0.05, t=float(k))
        fur.getSchema().set(AbcGeom.OCurvesSchemaSample(v3(pos), i32(counts), AbcGeom.CurveType.kLinear))
    still = AbcGeom.OCurves(top, "still")
    pos, counts = strands(3, lambda i: 3, base=(0.0, -1.0, 0.0))
    still.getSchema().set(AbcGeom.OCurvesSchemaSample(v3(pos), i32(counts), AbcGeom.CurveType.kLinear))
    del arch


def many_curves(path):
    """120 strands of 2 to 64 points in one object (arrays past every small-size edge)."""
    arch = Abc.OArchive(path)
    c = AbcGeom.OCurves(arch.getTop(), "groom")
    pos, counts = strands(120, lambda i: 2 + (i * 7) % 63)
    c.getSchema().set(AbcGeom.OCurvesSchemaSample(v3(pos), i32(counts), AbcGeom.CurveType.kLinear))
    del arch


def topology_changes(path):
    """Curves whose strand count changes between samples (a growing groom):
    readable, its animation left out with a warning."""
    arch = Abc.OArchive(path)
    tsi = arch.addTimeSampling(AbcCoreAbstract.TimeSampling(1.0 / 24.0, 0.0))
    c = AbcGeom.OCurves(arch.getTop(), "growing", tsi)
    for k in range(2):
        pos, counts = strands(3 + k, lambda i: 4)
        c.getSchema().set(AbcGeom.OCurvesSchemaSample(v3(pos), i32(counts), AbcGeom.CurveType.kLinear))
    del arch


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, make in (("static.abc", static_houdini_like), ("animated.abc", animated), ("many.abc", many_curves), ("topology.abc", topology_changes)):
        p = os.path.join(OUT, name)
        make(p)
        expected(p)
        print("wrote", p, os.path.getsize(p), "bytes")


if __name__ == "__main__":
    main()
