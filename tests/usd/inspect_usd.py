"""Opens USD files with Pixar's usd-core and prints what it sees, as JSON.

The Node tests run this on every file Tuft writes: Pixar's own library is the
client that matters. Per file: the default prim, up axis, the validation
errors of every registered validator, and per prim its type, Tuft
attributes, counts, a points checksum and the first/last points.

usage: python3 tests/usd/inspect_usd.py FILE...
"""
import json
import sys

from pxr import Usd, UsdGeom, UsdValidation


def inspect(path):
    stage = Usd.Stage.Open(path)
    registry = UsdValidation.ValidationRegistry()
    context = UsdValidation.ValidationContext(registry.GetOrLoadAllValidators())
    errors = [f"{e.GetName()}: {e.GetMessage()}" for e in context.Validate(stage)]
    prims = []
    for prim in stage.Traverse():
        entry = {"path": str(prim.GetPath()), "type": str(prim.GetTypeName())}
        for name in ("tuft:role", "tuft:scope", "tuft:layer"):
            a = prim.GetAttribute(name)
            if a and a.HasAuthoredValue():
                entry[name] = a.Get()
        points = None
        pa = prim.GetAttribute("points")
        if pa and pa.GetNumTimeSamples():
            times = pa.GetTimeSamples()
            entry["timeSamples"] = len(times)
            entry["sampleTimes"] = list(times)
            # The last sample's points, as the checksum below.
            last = pa.Get(times[-1])
            entry["lastSampleSum"] = float(sum(p[0] + 2 * p[1] + 3 * p[2] for p in last))
        if prim.IsA(UsdGeom.Mesh):
            mesh = UsdGeom.Mesh(prim)
            entry["faces"] = len(mesh.GetFaceVertexCountsAttr().Get())
            entry["faceVertexIndices"] = len(mesh.GetFaceVertexIndicesAttr().Get())
            points = mesh.GetPointsAttr().Get()
        if prim.IsA(UsdGeom.BasisCurves):
            curves = UsdGeom.BasisCurves(prim)
            counts = curves.GetCurveVertexCountsAttr().Get()
            entry["curves"] = len(counts)
            entry["curveType"] = curves.GetTypeAttr().Get()
            entry["curveVertexCounts"] = sum(counts)
            points = curves.GetPointsAttr().Get()
            source = UsdGeom.PrimvarsAPI(prim).GetPrimvar("tuft:source")
            if source:
                entry["source"] = list(source.Get())
                entry["sourceInterpolation"] = source.GetInterpolation()
            color = UsdGeom.PrimvarsAPI(prim).GetPrimvar("displayColor")
            if color and color.HasAuthoredValue():
                c = color.Get()
                entry["displayColor"] = {"interpolation": color.GetInterpolation(), "count": len(c), "first": list(c[0]), "last": list(c[-1])}
        if points is not None:
            entry["points"] = len(points)
            entry["sum"] = float(sum(p[0] + 2 * p[1] + 3 * p[2] for p in points))
            entry["first"] = list(points[0]) if len(points) else None
            entry["last"] = list(points[-1]) if len(points) else None
        prims.append(entry)
    default = stage.GetDefaultPrim()
    return {
        "file": path,
        "defaultPrim": str(default.GetPath()) if default else None,
        "upAxis": UsdGeom.GetStageUpAxis(stage),
        "timeCodes": [stage.GetStartTimeCode(), stage.GetEndTimeCode(), stage.GetTimeCodesPerSecond()],
        "errors": errors,
        "prims": prims,
    }


if __name__ == "__main__":
    print(json.dumps([inspect(p) for p in sys.argv[1:]]))
