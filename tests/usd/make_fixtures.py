"""Writes the USD fixtures the Rust tests read, with Pixar's usd-core, so the
readers are tested on files Pixar's library wrote (binary .usdc included).

usage: python3 tests/usd/make_fixtures.py   (writes tests/fixtures/usd/)
"""
import os

from pxr import Gf, Sdf, Usd, UsdGeom, Vt

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "..", "fixtures", "usd")


def grid(stage, path, n, y=0.0):
    mesh = UsdGeom.Mesh.Define(stage, path)
    pts, counts, idx = [], [], []
    for j in range(n + 1):
        for i in range(n + 1):
            pts.append(Gf.Vec3f(i / n, y, j / n))
    for j in range(n):
        for i in range(n):
            v = j * (n + 1) + i
            counts.append(4)
            idx += [v, v + n + 1, v + n + 2, v + 1]
    mesh.CreatePointsAttr(pts)
    mesh.CreateFaceVertexCountsAttr(counts)
    mesh.CreateFaceVertexIndicesAttr(idx)
    return mesh


def tuft_groom(path):
    """A groom in the Tuft convention: scalp, a sim layer and its style layer."""
    stage = Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    root = UsdGeom.Xform.Define(stage, "/Groom")
    stage.SetDefaultPrim(root.GetPrim())
    scalp = grid(stage, "/Groom/Scalp", 4)
    scalp.GetPrim().CreateAttribute("tuft:role", Sdf.ValueTypeNames.String, custom=True).Set("scalp")
    UsdGeom.Scope.Define(stage, "/Groom/face")
    sim = UsdGeom.BasisCurves.Define(stage, "/Groom/face/whiskers")
    pts = []
    for s in range(12):
        x, z = 0.1 + 0.07 * s, 0.2 + 0.05 * s
        pts += [Gf.Vec3f(x, 0.1 * i, z) for i in range(5)]
    sim.CreateCurveVertexCountsAttr([5] * 12)
    sim.CreatePointsAttr(pts)
    sim.CreateTypeAttr("linear")
    for name, value in (("tuft:role", "sim"), ("tuft:scope", "face")):
        sim.GetPrim().CreateAttribute(name, Sdf.ValueTypeNames.String, custom=True).Set(value)
    style = UsdGeom.BasisCurves.Define(stage, "/Groom/face/whiskers_style")
    src = [1, 6, 10]
    style.CreateCurveVertexCountsAttr([5] * 3)
    style.CreatePointsAttr([pts[5 * s + i] for s in src for i in range(5)])
    style.CreateTypeAttr("linear")
    for name, value in (("tuft:role", "style"), ("tuft:scope", "face"), ("tuft:layer", "whiskers")):
        style.GetPrim().CreateAttribute(name, Sdf.ValueTypeNames.String, custom=True).Set(value)
    UsdGeom.PrimvarsAPI(style.GetPrim()).CreatePrimvar(
        "tuft:source", Sdf.ValueTypeNames.IntArray, UsdGeom.Tokens.uniform
    ).Set(Vt.IntArray(src))
    stage.GetRootLayer().Save()


def foreign(path):
    """A groom without the convention: a rotated, scaled Xform, two meshes,
    cubic bspline curves under /Char/body, time-sampled points."""
    stage = Usd.Stage.CreateNew(path)
    char = UsdGeom.Xform.Define(stage, "/Char")
    xf = UsdGeom.Xformable(char)
    xf.AddTranslateOp().Set(Gf.Vec3d(0, 2, 0))
    xf.AddRotateYOp().Set(90.0)
    xf.AddScaleOp().Set(Gf.Vec3f(2, 2, 2))
    grid(stage, "/Char/skin", 3)
    grid(stage, "/Char/hat", 2, y=3.0)
    UsdGeom.Xform.Define(stage, "/Char/body")
    fur = UsdGeom.BasisCurves.Define(stage, "/Char/body/fur")
    fur.CreateTypeAttr("cubic")
    fur.CreateBasisAttr("bspline")
    fur.CreateWrapAttr("pinned")
    fur.CreateCurveVertexCountsAttr([4, 5])
    a = [Gf.Vec3f(0.25, 0.1 * i, 0.25) for i in range(4)]
    b = [Gf.Vec3f(0.75, 0.1 * i, 0.5) for i in range(5)]
    attr = fur.CreatePointsAttr()
    attr.Set(a + b, 1.0)
    attr.Set([p + Gf.Vec3f(0, 0, 0.1) for p in a + b], 2.0)
    stage.GetRootLayer().Save()


def animated(path):
    """The Tuft groom with a simulation cache from another tool: the scalp
    turns about y (time-sampled points) and the whiskers follow it with a
    swing of their own (a tilt about z through the root), 6 frames at 24 fps."""
    import math

    tuft_groom(path)
    stage = Usd.Stage.Open(path)
    stage.SetTimeCodesPerSecond(24)
    stage.SetStartTimeCode(1)
    stage.SetEndTimeCode(6)
    scalp = UsdGeom.Mesh(stage.GetPrimAtPath("/Groom/Scalp"))
    sim = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Groom/face/whiskers"))
    rest_scalp = scalp.GetPointsAttr().Get()
    rest_sim = sim.GetPointsAttr().Get()

    def turn(p, a, pivot):
        c, s = math.cos(a), math.sin(a)
        x, z = p[0] - pivot[0], p[2] - pivot[2]
        return Gf.Vec3f(pivot[0] + c * x + s * z, p[1], pivot[2] - s * x + c * z)

    def tilt(p, a, root):
        c, s = math.cos(a), math.sin(a)
        x, y = p[0] - root[0], p[1] - root[1]
        return Gf.Vec3f(root[0] + c * x - s * y, root[1] + s * x + c * y, p[2])

    for f in range(1, 7):
        a = 0.05 * (f - 1)
        scalp.GetPointsAttr().Set([turn(p, a, (0.5, 0, 0.5)) for p in rest_scalp], f)
        pts = []
        for k in range(12):
            root = rest_sim[5 * k]
            swung = [tilt(rest_sim[5 * k + i], 0.1 * (f - 1), root) for i in range(5)]
            pts += [turn(p, a, (0.5, 0, 0.5)) for p in swung]
        sim.GetPointsAttr().Set(pts, f)
    stage.GetRootLayer().Save()


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    tuft_groom(os.path.join(OUT, "tuft_groom.usdc"))
    tuft_groom(os.path.join(OUT, "tuft_groom.usda"))
    foreign(os.path.join(OUT, "foreign.usdc"))
    animated(os.path.join(OUT, "animated.usda"))
    print("wrote", OUT)
