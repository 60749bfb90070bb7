#!/usr/bin/python3
"""Every output's XDMF opens in ParaView's three XDMF readers: the XDMF Reader (vtkXdmfReader,
Xdmf 2) and Xdmf3 Reader S and T (vtkXdmf3Reader). A small sheet deck (discs, sheet nodes as
polylines, sheet elements) is run on 2 ranks; at every snapshot time each reader must give
each grid the rows of its snapshot as points and as cells (one vertex cell per disc or
element, one line per segment between sheet nodes), with its arrays.

  test_xdmf_readers.py MPIEXEC GEOSPAR DECK SCRATCH

The readers come with Debian's python3-paraview (cluster-scripts/setup-debian.sh installs
it). Without it the test exits 77, which CTest reports as skipped.
"""

import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

SKIP = 77
STEPS = 200  # snapshots at steps 0, 100 and 200
SNAPSHOT_EVERY = 100

try:
    import h5py
    from paraview import servermanager
    from paraview.simple import XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT, Delete
except ImportError as error:
    print(f"SKIP: ParaView's Python module is absent ({error}); install python3-paraview "
          "(cluster-scripts/setup-debian.sh) to open the XDMF in ParaView's readers")
    sys.exit(SKIP)

READERS = {
    "XDMF Reader": lambda path: XDMFReader(FileNames=[path]),
    "Xdmf3 Reader S": lambda path: Xdmf3ReaderS(FileName=[path]),
    "Xdmf3 Reader T": lambda path: Xdmf3ReaderT(FileName=[path]),
}
# Per grid: a point array and a cell array (or None) the reader must give it.
ARRAYS = {"discs": ("radius", None), "sheet_nodes": ("gid", "tension"), "sheet_elements": ("tension", None)}


def run_deck(mpiexec, geospar, deck, scratch):
    output = scratch / "run.h5"
    env = dict(os.environ, OMP_NUM_THREADS="1")
    command = [mpiexec, "--allow-run-as-root", "--oversubscribe", "--mca", "mpi_yield_when_idle", "1", "-np", "2",
               geospar, "run", str(deck), "-o", str(output), "--steps", str(STEPS),
               "--set", f"run.snapshot_every={SNAPSHOT_EVERY}", "--quiet"]
    result = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        sys.exit(f"geospar failed ({result.returncode}):\n{result.stdout}\n{result.stderr}")
    return output


def expected_grids(h5_path):
    """{time: {entity: (points, cells)}} from the HDF5 file's snapshots."""
    grids = {}
    with h5py.File(h5_path, "r") as f:
        for entity, snapshots in f["snapshots"].items():
            for index, group in snapshots.items():
                rows = group["position"].shape[0]
                if rows == 0:
                    continue  # left out of the XDMF
                if entity == "sheet_nodes":  # one line per element, one element per segment
                    cells = f[f"snapshots/sheet_elements/{index}/position"].shape[0]
                else:
                    cells = rows
                grids.setdefault(float(group.attrs["time"]), {})[entity] = (rows, cells)
    return grids


def leaves(data):
    """(name or None, dataset) of every non-composite dataset of `data`, depth first: the XDMF's
    top-level grids in file order (the Xdmf3 readers leave the blocks unnamed; Reader S puts
    them in one multi-piece block)."""
    if data is None:
        return
    if data.IsA("vtkMultiBlockDataSet") or data.IsA("vtkMultiPieceDataSet"):
        for b in range(data.GetNumberOfBlocks() if data.IsA("vtkMultiBlockDataSet") else data.GetNumberOfPieces()):
            child = data.GetBlock(b) if data.IsA("vtkMultiBlockDataSet") else data.GetPiece(b)
            meta = data.GetMetaData(b) if data.HasMetaData(b) else None
            name = meta.Get(data.NAME()) if meta is not None and meta.Has(data.NAME()) else None
            for leaf_name, leaf in leaves(child):
                yield leaf_name or name, leaf
    else:
        yield None, data


def top_level_grids(xdmf):
    """The names of the Domain's grids (one temporal collection per entity), in file order."""
    return [grid.get("Name") for grid in ET.parse(xdmf).getroot().find("Domain").findall("Grid")]


def check_reader(label, make, xdmf, expected, order):
    failures = []
    reader = make(str(xdmf))
    times = [float(t) for t in reader.TimestepValues] if reader.TimestepValues else []
    if sorted(times) != sorted(expected):
        failures.append(f"{label}: time steps {times}, expected {sorted(expected)}")
    for time in sorted(expected):
        reader.UpdatePipeline(time)
        blocks = list(leaves(servermanager.Fetch(reader)))
        present = [entity for entity in order if entity in expected[time]]
        if len(blocks) != len(present):
            failures.append(f"{label}: t={time}: {len(blocks)} blocks for the grids {present}")
            continue
        found = {}
        for entity, (name, data) in zip(present, blocks):
            if name is not None and name != entity:
                failures.append(f"{label}: t={time}: block {name} where {entity} was expected")
            found[entity] = data
        for entity, (points, cells) in expected[time].items():
            data = found.get(entity)
            if data is None:
                failures.append(f"{label}: t={time}: no {entity} grid (blocks: {sorted(found)})")
                continue
            got = (data.GetNumberOfPoints(), data.GetNumberOfCells())
            point_array, cell_array = ARRAYS[entity]
            ok = got == (points, cells) and data.GetPointData().GetArray(point_array) is not None
            ok = ok and (cell_array is None or data.GetCellData().GetArray(cell_array) is not None)
            print(f"{label}: t={time:g}: {entity}: {got[0]} points, {got[1]} cells"
                  f" (expected {points}, {cells}){'' if ok else '  <- WRONG'}")
            if not ok:
                failures.append(f"{label}: t={time}: {entity}: {got} points and cells (expected {(points, cells)}),"
                                f" arrays {point_array!r}/{cell_array!r}")
    Delete(reader)
    return failures


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    mpiexec, geospar, deck, scratch = sys.argv[1], sys.argv[2], Path(sys.argv[3]), Path(sys.argv[4]).absolute()
    shutil.rmtree(scratch, ignore_errors=True)
    scratch.mkdir(parents=True)
    h5_path = run_deck(mpiexec, geospar, deck, scratch)
    xdmf = h5_path.with_suffix(".xdmf")  # absolute: the Xdmf3 readers resolve the HDF5 name against it
    expected = expected_grids(h5_path)
    entities = {entity for grids in expected.values() for entity in grids}
    if entities != set(ARRAYS):
        sys.exit(f"the run wrote snapshots of {sorted(entities)}, not of {sorted(ARRAYS)}")
    failures = []
    for label, make in READERS.items():
        failures += check_reader(label, make, xdmf, expected, top_level_grids(xdmf))
    for failure in failures:
        print("FAILED:", failure)
    print(f"{len(READERS) - len({f.split(':')[0] for f in failures})} passed, "
          f"{len({f.split(':')[0] for f in failures})} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
