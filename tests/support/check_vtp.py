"""Strict check of a softgrain ParaView series (used by test_output_cli.cpp).

python3 check_vtp.py SERIES.pvd GRAINS
Parses the .pvd and every .vtp it lists with expat (xml.etree: any XML error
fails), checks the VTK structure, the softgrain arrays and their lengths, and
that every file has GRAINS polygons. Prints one line per file; exit 1 on the
first problem.
"""
import os
import sys
import xml.etree.ElementTree as ET

POINT = {"velocity": 3, "soft_pressure": 1, "soft_shear_stress": 1, "soft_area_ratio": 1, "soft_shear_strain": 1}
CELL = {"cell_type": 1, "body_id": 1, "other_id": 1, "kind": 1, "material": 1, "body_velocity": 3, "omega": 1,
        "rotation": 1, "area": 1, "force": 3, "normal": 3, "normal_force": 1, "tangential_force": 1}


def fail(msg):
    print("check_vtp: " + msg)
    sys.exit(1)


def values(array):
    return (array.text or "").split()


def check_arrays(path, parent, wanted, tuples):
    found = {a.get("Name"): a for a in parent.findall("DataArray")}
    for name, comps in wanted.items():
        if name not in found:
            fail(f"{path}: array {name} missing")
        a = found[name]
        if int(a.get("NumberOfComponents", "1")) != comps:
            fail(f"{path}: {name} has {a.get('NumberOfComponents')} components, expected {comps}")
        if len(values(a)) != comps * tuples:
            fail(f"{path}: {name} has {len(values(a))} values, expected {comps * tuples}")
    return found


def check_cells(path, piece, tag, count, points):
    arrays = {a.get("Name"): a for a in piece.find(tag).findall("DataArray")}
    conn = [int(v) for v in values(arrays["connectivity"])]
    off = [int(v) for v in values(arrays["offsets"])]
    if len(off) != count or (off and off[-1] != len(conn)) or any(b < a for a, b in zip(off, off[1:])):
        fail(f"{path}: {tag} offsets do not match {count} cells and {len(conn)} connectivity entries")
    if conn and (min(conn) < 0 or max(conn) >= points):
        fail(f"{path}: {tag} connectivity outside the {points} points")


def check_vtp(path, grains):
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "PolyData":
        fail(f"{path}: not a VTK PolyData file")
    piece = root.find("PolyData/Piece")
    n_pts, n_lines, n_polys = (int(piece.get(k)) for k in ("NumberOfPoints", "NumberOfLines", "NumberOfPolys"))
    if n_polys != grains:
        fail(f"{path}: {n_polys} polygons, expected {grains} grains")
    pts = piece.find("Points/DataArray")
    if int(pts.get("NumberOfComponents")) != 3 or len(values(pts)) != 3 * n_pts:
        fail(f"{path}: Points do not hold {n_pts} xyz triples")
    check_arrays(path, piece.find("PointData"), POINT, n_pts)
    cells = check_arrays(path, piece.find("CellData"), CELL, n_lines + n_polys)
    kinds = [int(v) for v in values(cells["cell_type"])]
    # VTK order: lines (contacts 1, walls 2) before polygons (grains 0).
    lines = kinds[:n_lines]
    if lines != sorted(lines) or not set(lines) <= {1, 2} or kinds[n_lines:] != [0] * n_polys:
        fail(f"{path}: cell_type is not contacts and walls, then grains")
    check_cells(path, piece, "Lines", n_lines, n_pts)
    check_cells(path, piece, "Polys", n_polys, n_pts)
    contacts = kinds.count(1)
    print(f"{os.path.basename(path)}: points {n_pts} grains {n_polys} contacts {contacts} walls {kinds.count(2)}")


def main():
    pvd, grains = sys.argv[1], int(sys.argv[2])
    root = ET.parse(pvd).getroot()
    sets = root.findall("Collection/DataSet")
    if root.get("type") != "Collection" or not sets:
        fail(f"{pvd}: no DataSet in a Collection")
    times = [float(d.get("timestep")) for d in sets]
    if times != sorted(times):
        fail(f"{pvd}: time steps not increasing")
    for d in sets:
        check_vtp(os.path.join(os.path.dirname(pvd), d.get("file")), grains)
    print(f"series: {len(sets)} files")


main()
