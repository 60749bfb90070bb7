#!/usr/bin/python3
"""The generated pass of bad deck input: `geospar <command> DECK --check` on variants of
every shipped deck must exit 0 or 2, within a time limit, without a crash, an abort, an
uncaught exception or a sanitizer report, with a message when it exits 2, and write nothing.

Variants (deterministic): every numeric key of the decks of DECKS/*.toml (the keys of the
files they include too, set through the including deck) set to each of BAD_VALUES by
`--set key=value`, once per command (a key shared by several decks of one command is set
in one of them, the decks taken in turn); in a numeric array (a point list, a vector) its
first and its last number in turn; each deck file and each included soil file cut at a
few points; and files of seeded random bytes.

  deck_bad_values.py GEOSPAR DECKS SCRATCH [--every N] [--jobs J] [--timeout S] [--show-accepted]

--every N runs every N-th variant only (a fixed subset, for the sanitizer build); --jobs
runs side by side (default 3: two cores, and a run's wait for its output).
Exit status 0 when every variant behaves, 1 otherwise (each failure printed).
"""

import argparse
import concurrent.futures
import os
import queue
import random
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

BAD_VALUES = ["nan", "inf", "-inf", "0", "-1", "1e300"]
CUT_FRACTIONS = [0.2, 0.5, 0.8]
RANDOM_FILES = 4
RANDOM_SEED = 20261223
COMMAND_OF_KIND = {"simulation": "run", "biaxial": "biaxial", "pullout": "pullout", "calibration": "calibrate",
                   "study": "study"}
# Printed only by a crash, an escaped exception or a sanitizer.
FORBIDDEN = ["terminate called", "uncaught", "Sanitizer", "runtime error:", "Segmentation fault", "Aborted",
             "MPI_ABORT", "core dumped", "std::bad_alloc"]


def merged_document(path):
    """The deck's TOML with its included files' tables merged in (as geospar merges them)."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    includes = doc.pop("include", [])
    for name in [includes] if isinstance(includes, str) else includes:
        merge(doc, merged_document(path.parent / name))
    return doc


def merge(into, other):
    for key, value in other.items():
        if key in into and isinstance(into[key], dict) and isinstance(value, dict):
            merge(into[key], value)
        elif key in into and isinstance(into[key], list) and isinstance(value, list):
            into[key] = value + into[key]
        else:
            into[key] = value


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def toml_value(v):
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(e) for e in v) + "]"
    if isinstance(v, float):
        return repr(v)  # inf, nan and 1e+300 are TOML too
    return str(v)


def number_positions(v, prefix=()):
    """The index paths of the numbers in a nested array."""
    if is_number(v):
        return [prefix]
    if isinstance(v, list):
        return [p for i, e in enumerate(v) for p in number_positions(e, prefix + (i,))]
    return []


def replaced(v, position, text):
    """The TOML text of array `v` with the number at `position` written as `text`."""
    if not position:
        return text
    return "[" + ", ".join(replaced(e, position[1:], text) if i == position[0] else toml_value(e)
                           for i, e in enumerate(v)) + "]"


def assignments(doc, path=""):
    """(key path, value text → assignment) for every numeric key: one per number to replace."""
    out = []
    for key, value in doc.items():
        full = f"{path}.{key}" if path else key
        if isinstance(value, dict):
            out += assignments(value, full)
        elif isinstance(value, list) and value and all(isinstance(e, dict) for e in value):
            for i, table in enumerate(value):
                out += assignments(table, f"{full}[{i}]")
        elif is_number(value):
            out.append((full, lambda text, full=full: f"{full}={text}"))
        elif isinstance(value, list):
            positions = number_positions(value)
            for position in sorted({positions[0], positions[-1]}) if positions else []:
                out.append((full + "".join(f"[{i}]" for i in position),
                            lambda text, full=full, value=value, position=position:
                            f"{full}={replaced(value, position, text)}"))
    return out


def command_of(deck):
    return COMMAND_OF_KIND.get(merged_document(deck).get("kind"), "run")


def variants(decks, scratch):
    """(label, command, deck path, extra arguments), in a fixed order."""
    # A key that several decks of one command share (the pull-outs' geometry, a soil's
    # state) is varied in one of them, taken in turn: each deck gets its share.
    decks_with = {}
    for deck in decks:
        for key, assign in assignments(merged_document(deck)):
            decks_with.setdefault((command_of(deck), key), []).append((deck, assign))
    out = []
    for n, ((command, key), holders) in enumerate(sorted(decks_with.items(), key=lambda kv: kv[0])):
        deck, assign = holders[n % len(holders)]
        for text in BAD_VALUES:
            out.append((f"{deck.name} --set {key}={text}", command, deck, ["--set", assign(text)]))
    # Cut files: a copy of the deck folder per cut file, so that includes and the
    # calibrations' biaxial decks resolve as in the original.
    cuts = [(deck, deck) for deck in decks]
    for soil in sorted((decks[0].parent / "soils").glob("*.toml")):
        user = next((d for d in decks if f"soils/{soil.name}" in d.read_text()), None)
        if user:
            cuts.append((user, soil))
    for n, (deck, cut) in enumerate(cuts):
        text = cut.read_bytes()
        command = command_of(deck)
        for fraction in CUT_FRACTIONS:
            folder = scratch / f"cut{n}-{int(100 * fraction)}"
            shutil.copytree(decks[0].parent, folder)
            (folder / cut.relative_to(decks[0].parent)).write_bytes(text[:int(fraction * len(text))])
            out.append((f"{cut.name} cut at {int(100 * fraction)} % (via {deck.name})", command,
                        folder / deck.name, []))
    rng = random.Random(RANDOM_SEED)
    for k in range(RANDOM_FILES):
        path = scratch / f"random{k}.toml"
        size = rng.randrange(16, 2048)
        if k % 2 == 0:
            path.write_bytes(bytes(rng.randrange(256) for _ in range(size)))
        else:  # TOML-like characters: it parses further before it fails
            path.write_text("".join(rng.choice('ab=[]{}."\n 0123456789.e-+,#') for _ in range(size)))
        out.append((f"random bytes {k}", "run", path, []))
    return out


# One rank without mpirun, started in a twentieth of the default's time: no daemon, and
# only the point-to-point layers a lone rank uses (the default's network layers wait).
SINGLETON = {"OMPI_MCA_ess_singleton_isolated": "1", "OMPI_MCA_pml": "ob1", "OMPI_MCA_btl": "self"}


def check(geospar, variant, workdir, tmpdir, timeout, show_accepted):
    """A sentence saying what went wrong, or None. `tmpdir`: this run's alone (Open MPI's
    session folder: singletons without a daemon all name theirs alike)."""
    label, command, deck, extra = variant
    workdir.mkdir()
    env = dict(os.environ, OMP_NUM_THREADS="1", TMPDIR=str(tmpdir), **SINGLETON)
    try:
        r = subprocess.run([geospar, command, str(deck), "--check", *extra], cwd=workdir, env=env,
                           capture_output=True, text=True, errors="replace", timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"{label}: no exit within {timeout} s"
    output = r.stdout + r.stderr
    problems = []
    if r.returncode not in (0, 2):
        problems.append(f"exit status {r.returncode}")
    problems += [f"printed '{word}'" for word in FORBIDDEN if word in output]
    if r.returncode == 2 and "geospar: error: " not in output:
        problems.append("exit status 2 without a message")
    if r.returncode == 2 and extra and "key '" not in output:
        problems.append("a refused --set without the key its message names")
    if any(workdir.iterdir()):
        problems.append("wrote " + ", ".join(p.name for p in workdir.iterdir()))
    shutil.rmtree(workdir)
    if problems:
        return f"{label}: {'; '.join(problems)}\n    {output.strip()[-600:]}"
    if show_accepted and r.returncode == 0:
        print("accepted", label, flush=True)
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("geospar")
    parser.add_argument("decks", type=Path)
    parser.add_argument("scratch", type=Path)
    parser.add_argument("--every", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=20.0)
    parser.add_argument("--show-accepted", action="store_true", help="name each variant that --check accepts")
    args = parser.parse_args()
    args.scratch = args.scratch.resolve()
    shutil.rmtree(args.scratch, ignore_errors=True)
    args.scratch.mkdir(parents=True)
    decks = sorted(args.decks.resolve().glob("*.toml"))
    chosen = variants(decks, args.scratch)[::args.every]
    slots = queue.Queue()
    for k in range(args.jobs):
        (args.scratch / f"tmp{k}").mkdir()
        slots.put(args.scratch / f"tmp{k}")

    def run(numbered):
        tmpdir = slots.get()
        try:
            return check(args.geospar, numbered[1], args.scratch / f"work{numbered[0]}", tmpdir, args.timeout,
                         args.show_accepted)
        finally:
            slots.put(tmpdir)

    start = time.monotonic()
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        failures = [f for f in pool.map(run, enumerate(chosen)) if f]
    for f in failures:
        print("FAILED", f)
    print(f"deck_bad_values: {len(chosen)} variants, {len(failures)} failed, {time.monotonic() - start:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
