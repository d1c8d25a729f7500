"""PyAlembic's view of an Alembic file, as one JSON object on stdout: for
each object its path and schema; for curves the curve count, point count, a
checksum of the points, the width and every arbGeomParam's values; per
object its time samples (count and times); archive-level top attributes.

usage: python3 tests/alembic/inspect_abc.py FILE.abc
"""
import json
import sys

from alembic3d import Abc, AbcGeom


def arb_values(params):
    out = {}
    if not params.valid():
        return out
    for i in range(params.getNumProperties()):
        h = params.getPropertyHeader(i)
        name = h.getName()
        if h.isArray():
            p = Abc.IArrayProperty(params, name)
            v = p.getValue(Abc.ISampleSelector(0))
            out[name] = {"scope": h.getMetaData().get("geoScope"), "values": [x if isinstance(x, str) else float(x) for x in v][:8], "count": len(v)}
        elif h.isCompound():
            out[name] = {"compound": True}
    return out


def main(path):
    arch = Abc.IArchive(path)
    objects = []

    def walk(o):
        for c in o.children:
            entry = {"path": c.getFullName(), "schema": c.getMetaData().get("schema")}
            if AbcGeom.ICurves.matches(c.getHeader()):
                s = AbcGeom.ICurves(c, Abc.WrapExistingFlag.kWrapExisting).getSchema()
                v = s.getValue(Abc.ISampleSelector(0))
                pos = v.getPositions()
                counts = [int(x) for x in v.getCurvesNumVertices()]
                entry.update({
                    "curves": len(counts),
                    "points": len(pos),
                    "counts_head": counts[:8],
                    "sum": sum(float(p[0]) + 2 * float(p[1]) + 3 * float(p[2]) for p in pos),
                    "first": [float(pos[0][0]), float(pos[0][1]), float(pos[0][2])] if len(pos) else None,
                    "type": str(v.getType()),
                    "wrap": str(v.getWrap()),
                    "samples": s.getNumSamples(),
                    "times": [s.getTimeSampling().getSampleTime(k) for k in range(s.getNumSamples())],
                    "last_first": None,
                    "arb": arb_values(s.getArbGeomParams()),
                })
                w = s.getWidthsParam()
                if w.valid():
                    ws = w.getExpandedValue(Abc.ISampleSelector(0))
                    entry["width"] = [float(x) for x in ws.getVals()][:4]
                    entry["width_scope"] = str(ws.getScope())
                if s.getNumSamples() > 1:
                    last = s.getValue(Abc.ISampleSelector(s.getNumSamples() - 1)).getPositions()
                    entry["last_first"] = [float(last[0][0]), float(last[0][1]), float(last[0][2])]
            elif AbcGeom.IPolyMesh.matches(c.getHeader()):
                s = AbcGeom.IPolyMesh(c, Abc.WrapExistingFlag.kWrapExisting).getSchema()
                v = s.getValue(Abc.ISampleSelector(0))
                entry.update({
                    "points": len(v.getPositions()),
                    "faces": len(v.getFaceCounts()),
                    "face0": [int(x) for x in v.getFaceIndices()[: int(v.getFaceCounts()[0])]] if len(v.getFaceCounts()) else [],
                    "samples": s.getNumSamples(),
                })
            elif AbcGeom.IXform.matches(c.getHeader()):
                x = AbcGeom.IXform(c, Abc.WrapExistingFlag.kWrapExisting).getSchema()
                m = x.getValue().getMatrix()
                entry["identity"] = all(m[i][j] == (1.0 if i == j else 0.0) for i in range(4) for j in range(4))
                entry["arb"] = arb_values(x.getArbGeomParams())
            objects.append(entry)
            walk(c)

    walk(arch.getTop())
    print(json.dumps({"objects": objects}))


if __name__ == "__main__":
    main(sys.argv[1])
