#!/usr/bin/python3
"""Compare two coldgas builds output for output, bit for bit.

    tools/compare_builds.py BUILD_A/tools/coldgas BUILD_B/tools/coldgas
        [--python-a BUILD_A/python --python-b BUILD_B/python] [--out DIR] [--only REGEX]
        [--jobs N] [--quick] [--cases FILE] [--inputs TREE] [--storage] [--list]
    tools/compare_builds.py --self-test [COLDGAS]

Runs both executables on the same inputs (the scenarios and tests/data of --inputs, by default
the tree holding this script, so that both builds read the same files by the same absolute
paths) and compares every output of every case of --cases (default tools/compare_cases.toml):

- HDF5 files: every group and dataset name (missing or extra listed), each dataset's HDF5 type
  (so a string's length and padding too), shape and every element's bits (NaN patterns
  included), every attribute of the root, the groups and the datasets. --storage also compares
  each dataset's chunking, filters and fill value (not part of the format, so off by default).
- JSON (standard output of --json, .json files, JSON-valued HDF5 attributes): every key
  (missing or extra listed, and their order), every number by its printed text, every string,
  boolean and null; then the text itself, so a change of formatting alone is a difference too.
- Text (size, simulate, select ... printouts, CSV, GMAT scripts, the report's HTML): byte for
  byte, but for the spans IGNORED_TEXT below masks.
- The exit status of every run; where either exits non-zero, the first line of standard error
  (info log lines skipped; the error cases run with -q); on every run, stderr's warning lines.

What is not compared is this explicit list (the values change from one run to the next):
IGNORED_JSON_KEYS, IGNORED_HDF5_ATTRIBUTES and IGNORED_TEXT below.

It prints one line per case (`same` or `DIFFERS`: what, where, the first differing element with
both values; further differences indented below), then `N cases, N same, N differ`, and exits 1
if anything differs (2 on bad usage). Each build writes under OUT/a/CASE and OUT/b/CASE (the run's
stdout, stderr, exit status and files); OUT/differences.txt lists every difference found and
OUT/timings.txt the CPU seconds of every run. OUT is --out or a temporary directory, removed only
when everything is the same and neither --out nor --keep was given.

With --python-a/--python-b it also runs the [[python]] calls of the cases file through each
build's module (`import coldgas` from that directory) and compares the returned objects, dicts
and numpy arrays, as JSON, exactly (arrays by dtype, shape and bytes).

--self-test checks this script: synthetic files with one element, one attribute, one JSON
number, one text line changed (and the ignored fields changed, which must stay `same`); with a
COLDGAS executable also its real simulate -o and size --json outputs run twice (same), and then
one dataset element and one JSON number perturbed in a copy (differs). ctest runs it
(compare_builds_self_test, a few seconds).

Cases are data (tools/compare_cases.toml): a new switch is a line in [variants]; a new command or
output a [[command]] entry; the file's header says how. --list prints the expanded cases and
their command lines. The default set: 438 cases (10 of them a [[maneuver]] timeline), 33 s of CPU per build (3 min wall on the
shared 2-core machine under a load of 9); --quick (each command on the first scenario of each of
its groups, the variants and calls marked quick: 120 cases with the Python calls) a third of that.
--only REGEX keeps the cases whose name it finds (`--only '^simulate-o/'`, `--only python/`).
"""

import argparse
import concurrent.futures
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TREE = os.path.dirname(HERE)

# ---------------------------------------------------------------------------------------------
# What is NOT compared: the whole list. Everything else is compared bit for bit / byte for byte.
# ---------------------------------------------------------------------------------------------
# JSON keys whose values are wall-clock seconds (simulate, sweep, montecarlo, optimize, assess
# --json; also inside JSON-valued attributes and the Python module's dicts).
IGNORED_JSON_KEYS = {"wall_time_s"}
# HDF5 attributes that hold the time of writing (every file's root).
IGNORED_HDF5_ATTRIBUTES = {"created_utc"}
# HDF5 string attributes that hold a JSON object: compared as JSON (so with IGNORED_JSON_KEYS).
JSON_HDF5_ATTRIBUTES = {"simulation_summary"}
# Text spans masked before comparing text outputs: (kind, regex), kind "text" (printouts, CSV,
# scripts), "html" or "*". The spans of the regex's groups are masked, the rest of the match and
# of the line is compared.
IGNORED_TEXT = [
    ("text", re.compile(r"(?m)^  wall time +([0-9.]+ m?s)$")),  # simulate, assess: "  wall time 6.760 ms"
    # sweep: "63 points in 0.04 s on 2 threads (1413 points/s)"
    ("text", re.compile(r"(?m)^\d+ points in ([0-9.]+) s on \d+ threads? \(([0-9.]+) points/s\)")),
    # montecarlo: "40 runs in 0.42 s on 1 process x 1 thread (94.7 runs/s, 94.7 runs/s per core)"
    ("text", re.compile(r"(?m)^\d+ runs in ([0-9.]+) s on .*\(([0-9.]+) runs/s, ([0-9.]+) runs/s per")),
    # report: "coldgas 0.1.0 &middot; 2026-12-23T20:30:26Z</p>", the replay's "0.039 s wall time"
    ("html", re.compile(r"&middot; (\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)</p>")),
    ("html", re.compile(r"<td>\d+ steps, \d+ events, ([0-9.]+) s wall time</td>")),
    # report with studies: "(as <code>coldgas assess</code>; 3.84 s)", "20 runs, seed 3, 0.16 s."
    ("html", re.compile(r"\(as <code>coldgas (?:assess|optimize)</code>; ([0-9.]+) s\)")),
    ("html", re.compile(r"\d+ runs, seed \d+, ([0-9.]+) s\. More runs")),
    # optimize: "789 evaluations (169 grid, 347 optimisation, 273 shadow prices) in 0.34 s on 2 threads"
    ("text", re.compile(r"(?m)^\d+ evaluations \(.*\) in ([0-9.]+) s on \d+ threads?$")),
]

OUTPUT_KINDS = {".h5": "hdf5", ".json": "json", ".html": "html"}  # any other file: text


# ---------------------------------------------------------------------------------------------
# Values and where they differ
# ---------------------------------------------------------------------------------------------
def float_text(value):
    """A float with its bits: '3.1256e+05 (0x4113...)'."""
    bits = np.asarray(value, dtype=np.float64).view(np.uint64).item()
    return f"{float(value)!r} (0x{bits:016x})"


def element_text(value):
    if isinstance(value, (float, np.floating)) and np.asarray(value).dtype.itemsize == 8:
        return float_text(value)
    if isinstance(value, np.floating):
        return f"{value!r} (bits {np.asarray(value).tobytes().hex()})"
    if isinstance(value, bytes):
        return repr(value.rstrip(b"\0")) + (" (NUL-padded)" if value.endswith(b"\0") else "")
    text = repr(value.item() if isinstance(value, np.generic) else value)
    return text if len(text) <= 200 else text[:200] + "..."


def compare_arrays(a, b, where):
    """Differences of two numpy arrays: dtype, shape, then every element's bytes."""
    a = np.asarray(a)
    b = np.asarray(b)
    if a.dtype != b.dtype:
        return [f"{where}: dtype {a.dtype} vs {b.dtype}"]
    if a.shape != b.shape:
        return [f"{where}: shape {a.shape} vs {b.shape}"]
    flat_a = a.reshape(-1)
    flat_b = b.reshape(-1)
    if a.dtype.kind == "O":  # variable-length strings and the like: element by element
        differing = [i for i in range(flat_a.size) if type(flat_a[i]) is not type(flat_b[i]) or flat_a[i] != flat_b[i]]
    else:
        width = a.dtype.itemsize
        bytes_a = np.ascontiguousarray(flat_a).view(np.uint8).reshape(flat_a.size, width)
        bytes_b = np.ascontiguousarray(flat_b).view(np.uint8).reshape(flat_b.size, width)
        differing = np.flatnonzero((bytes_a != bytes_b).any(axis=1)).tolist()
    if not differing:
        return []
    first = differing[0]
    index = list(np.unravel_index(first, a.shape)) if a.shape else []
    at = f"element {index}" if a.shape else "value"
    nan_a = np.isnan(flat_a).sum() if a.dtype.kind == "f" else 0
    nan_b = np.isnan(flat_b).sum() if b.dtype.kind == "f" else 0
    nans = f"; NaN count {nan_a} vs {nan_b}" if nan_a != nan_b else ""
    return [f"{where}: {len(differing)} of {flat_a.size} elements differ, first {at}: "
            f"{element_text(flat_a[first])} vs {element_text(flat_b[first])}{nans}"]


# ---------------------------------------------------------------------------------------------
# JSON: numbers kept as their printed text, keys in their order
# ---------------------------------------------------------------------------------------------
class Number(str):
    """A JSON number as printed."""


class Object(list):
    """A JSON object as its (key, value) pairs, in order."""


def load_json(text):
    return json.loads(text, parse_float=Number, parse_int=Number, parse_constant=Number, object_pairs_hook=Object)


def number_text(text):
    try:
        return f"{text} (0x{np.float64(float(text)).view(np.uint64).item():016x})"
    except ValueError:
        return text


def ndarray_of(obj):
    """The numpy array a Python dump stored as {"__ndarray__": ...}, else None."""
    if isinstance(obj, Object) and len(obj) == 1 and obj[0][0] == "__ndarray__":
        spec = dict(obj[0][1])
        dtype = np.dtype(spec["dtype"])
        shape = tuple(int(n) for n in spec["shape"])
        if dtype.kind == "O":
            return np.array(list(spec["values"]), dtype=object).reshape(shape)
        return np.frombuffer(bytes.fromhex(spec["hex"]), dtype=dtype).reshape(shape)
    return None


def compare_json_values(a, b, where, out):
    array_a, array_b = ndarray_of(a), ndarray_of(b)
    if array_a is not None or array_b is not None:
        if array_a is None or array_b is None:
            out.append(f"{where}: an array in one, not in the other")
        else:
            out.extend(compare_arrays(array_a, array_b, where))
        return
    if type(a) is not type(b):
        out.append(f"{where}: {json_kind(a)} {short(a)} vs {json_kind(b)} {short(b)}")
    elif isinstance(a, Object):
        keys_a = [k for k, _ in a]
        keys_b = [k for k, _ in b]
        for key in sorted(set(keys_a) - set(keys_b)):
            out.append(f"{where}.{key}: missing in B")
        for key in sorted(set(keys_b) - set(keys_a)):
            out.append(f"{where}.{key}: extra in B")
        values_b = dict(b)
        for key, value in a:
            if key in values_b and key not in IGNORED_JSON_KEYS:
                compare_json_values(value, values_b[key], f"{where}.{key}", out)
        common_a = [k for k in keys_a if k in values_b]
        common_b = [k for k in keys_b if k in dict(a)]
        if common_a != common_b:
            out.append(f"{where}: key order differs: {common_a} vs {common_b}")
        if len(set(keys_a)) != len(keys_a) or len(set(keys_b)) != len(keys_b):
            if sorted(keys_a) != sorted(keys_b):
                out.append(f"{where}: duplicate keys differ")
    elif isinstance(a, list):
        if len(a) != len(b):
            out.append(f"{where}: {len(a)} elements vs {len(b)}")
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json_values(x, y, f"{where}[{i}]", out)
    elif isinstance(a, Number):
        if a != b:
            out.append(f"{where}: {number_text(a)} vs {number_text(b)}")
    elif a != b:
        out.append(f"{where}: {short(a)} vs {short(b)}")


def json_kind(value):
    return {Number: "number", Object: "object", list: "array", str: "string", bool: "boolean"}.get(
        type(value), "null")


def short(value):
    text = json.dumps(value) if not isinstance(value, Number) else str(value)
    return text if len(text) <= 120 else text[:120] + "..."


def mask_ignored_json(text):
    for key in IGNORED_JSON_KEYS:
        text = re.sub(r'("' + re.escape(key) + r'"\s*:\s*)(-?[0-9][0-9.eE+-]*|null|"[^"]*")', r"\1<ignored>", text)
    return text


def compare_json_text(text_a, text_b, where):
    try:
        a = load_json(text_a)
    except ValueError as error:
        a = error
    try:
        b = load_json(text_b)
    except ValueError as error:
        b = error
    if isinstance(a, ValueError) or isinstance(b, ValueError):
        if isinstance(a, ValueError) and isinstance(b, ValueError):
            return compare_text(text_a, text_b, where + " (not JSON in either)")
        return [f"{where}: not JSON in {'A' if isinstance(a, ValueError) else 'B'}: "
                f"{a if isinstance(a, ValueError) else b}"]
    out = []
    compare_json_values(a, b, where + " $", out)
    if not out:
        out = compare_text(mask_ignored_json(text_a), mask_ignored_json(text_b), where + " (formatting)")
    return out


# ---------------------------------------------------------------------------------------------
# Text
# ---------------------------------------------------------------------------------------------
def mask_text(text, kind):
    for where, pattern in IGNORED_TEXT:
        if where in ("*", kind):
            pieces, end = [], 0
            for match in pattern.finditer(text):
                spans = [match.span(g) for g in range(1, pattern.groups + 1)] or [match.span()]
                for start, stop in spans:
                    if start >= 0:
                        pieces += [text[end:start], "<ignored>"]
                        end = stop
            text = "".join(pieces) + text[end:]
    return text


def compare_text(text_a, text_b, where, kind="text"):
    text_a = mask_text(text_a, kind)
    text_b = mask_text(text_b, kind)
    if text_a == text_b:
        return []
    lines_a = text_a.splitlines(keepends=True)
    lines_b = text_b.splitlines(keepends=True)
    for number, (x, y) in enumerate(zip(lines_a, lines_b), start=1):
        if x != y:
            column = next((i for i, (p, q) in enumerate(zip(x, y)) if p != q), min(len(x), len(y)))
            start = max(0, column - 40)
            differing = sum(1 for p, q in zip(lines_a, lines_b) if p != q) + abs(len(lines_a) - len(lines_b))
            return [f"{where}: {differing} lines differ, first line {number} column {column + 1}: "
                    f"{x[start:column + 60]!r} vs {y[start:column + 60]!r}"]
    common = min(len(lines_a), len(lines_b))
    extra = lines_a[common] if len(lines_a) > common else lines_b[common]
    return [f"{where}: {len(lines_a)} lines vs {len(lines_b)}, the first {common} equal; first extra: {extra[:100]!r}"]


# ---------------------------------------------------------------------------------------------
# HDF5
# ---------------------------------------------------------------------------------------------
def h5_objects(f):
    objects = {"/": f}
    f.visititems(lambda name, obj: objects.__setitem__("/" + name, obj))
    return objects


def attribute_value(obj, name):
    """(HDF5 type, value as a numpy array) of one attribute."""
    attribute = h5py.h5a.open(obj.id, name.encode())
    value = obj.attrs[name]
    return attribute.get_type(), value


def compare_attributes(obj_a, obj_b, where):
    out = []
    names_a, names_b = set(obj_a.attrs.keys()), set(obj_b.attrs.keys())
    for name in sorted(names_a - names_b):
        out.append(f"{where} @{name}: attribute missing in B")
    for name in sorted(names_b - names_a):
        out.append(f"{where} @{name}: attribute extra in B")
    for name in sorted(names_a & names_b):
        if name in IGNORED_HDF5_ATTRIBUTES:
            continue
        type_a, value_a = attribute_value(obj_a, name)
        type_b, value_b = attribute_value(obj_b, name)
        at = f"{where} @{name}"
        if name in JSON_HDF5_ATTRIBUTES and same_string_type(type_a, type_b):
            out.extend(compare_json_text(as_text(value_a), as_text(value_b), at))
            continue
        if not type_a.equal(type_b):
            out.append(f"{at}: HDF5 type differs ({np.asarray(value_a).dtype} vs {np.asarray(value_b).dtype}, "
                       f"size {type_a.get_size()} vs {type_b.get_size()}): {short_value(value_a)} vs {short_value(value_b)}")
            continue
        if isinstance(value_a, (str, bytes)) and isinstance(value_b, (str, bytes)):
            if value_a != value_b:
                out.extend(compare_text(as_text(value_a), as_text(value_b), at) or [f"{at}: {value_a!r} vs {value_b!r}"])
        else:
            out.extend(compare_arrays(value_a, value_b, at))
    return out


def short_value(value):
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return text if len(text) <= 100 else text[:100] + "..."


def same_string_type(type_a, type_b):
    """Both fixed-length strings of the same padding and character set, whatever their lengths
    (a JSON attribute's length follows its ignored wall time's digits)."""
    return (isinstance(type_a, h5py.h5t.TypeStringID) and isinstance(type_b, h5py.h5t.TypeStringID)
            and not type_a.is_variable_str() and not type_b.is_variable_str()
            and type_a.get_strpad() == type_b.get_strpad() and type_a.get_cset() == type_b.get_cset())


def as_text(value):
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value[()]
    if isinstance(value, bytes):
        return value.rstrip(b"\0").decode("utf-8", "replace")
    return str(value)


STORAGE = ("chunks", "compression", "compression_opts", "shuffle", "fletcher32", "scaleoffset", "maxshape", "fillvalue")


def compare_hdf5(path_a, path_b, where, storage=False):
    out = []
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        objects_a, objects_b = h5_objects(fa), h5_objects(fb)
        for name in sorted(set(objects_a) - set(objects_b)):
            out.append(f"{where} {name}: {kind_of(objects_a[name])} missing in B")
        for name in sorted(set(objects_b) - set(objects_a)):
            out.append(f"{where} {name}: {kind_of(objects_b[name])} extra in B")
        for name in sorted(set(objects_a) & set(objects_b)):
            a, b = objects_a[name], objects_b[name]
            at = f"{where} {name}"
            if kind_of(a) != kind_of(b):
                out.append(f"{at}: {kind_of(a)} vs {kind_of(b)}")
                continue
            out.extend(compare_attributes(a, b, at))
            if isinstance(a, h5py.Dataset):
                if not a.id.get_type().equal(b.id.get_type()):
                    out.append(f"{at}: HDF5 type differs ({a.dtype} vs {b.dtype}, "
                               f"size {a.id.get_type().get_size()} vs {b.id.get_type().get_size()})")
                    continue
                if a.shape != b.shape:
                    out.append(f"{at}: shape {a.shape} vs {b.shape}")
                    continue
                out.extend(compare_arrays(a[()], b[()], at))
                if storage:
                    for field in STORAGE:
                        x, y = storage_field(a, field), storage_field(b, field)
                        if repr(x) != repr(y):
                            out.append(f"{at}: storage {field} {x!r} vs {y!r}")
    return out


def storage_field(dataset, field):
    if field == "fillvalue" and dataset.dtype.kind == "O":
        # h5py 3.7 crashes reading a variable-length string's fill value: whether one is defined
        return f"defined: {dataset.id.get_create_plist().fill_value_defined()}"
    return getattr(dataset, field)


def kind_of(obj):
    return "dataset" if isinstance(obj, h5py.Dataset) else "group"


# ---------------------------------------------------------------------------------------------
# Cases
# ---------------------------------------------------------------------------------------------
class SetupError(Exception):
    """A case file, a build or a module that cannot be used (exit status 2)."""


class Case:
    def __init__(self, name, argv, stdout, files):
        self.name = name
        self.argv = argv
        self.stdout = stdout  # "json", "text" or "ignore"
        self.files = files


def expand_cases(cases_path, inputs, quick):
    with open(cases_path, "rb") as f:
        spec = tomllib.load(f)
    places = {"scenarios": os.path.join(inputs, "scenarios"), "data": os.path.join(inputs, "tests", "data")}

    def substitute(token):
        for key, value in places.items():
            token = token.replace("{" + key + "}", value)
        return token

    groups = spec.get("groups", {})
    variants = []
    for name, variant in spec.get("variants", {}).items():
        if isinstance(variant, str):
            variant = {"set": variant}
        variants.append((name, variant.get("scenario", "default.toml"), shlex.split(variant.get("set", "")),
                         bool(variant.get("quick", False))))
    cases = []
    for command in spec.get("command", []):
        targets = []
        for group in command["on"]:
            if group == "variants":
                chosen = [v for v in variants if v[3]] if quick else variants
                targets += [("variant/" + name, scenario, sets) for name, scenario, sets, _ in chosen]
            else:
                if group not in groups:
                    raise SetupError(f"{cases_path}: command {command['name']}: unknown group {group!r}")
                entries = groups[group][:1] if quick else groups[group]
                targets += [(entry.removesuffix(".toml"), entry, []) for entry in entries]
        for target, scenario, sets in targets:
            argv = []
            for token in shlex.split(command["args"]):
                if token == "{set}":
                    for assignment in sets:
                        argv += ["--set", assignment]
                else:
                    argv.append(substitute(token.replace("{scenario}", os.path.join("{scenarios}", scenario))))
            cases.append(Case(f"{command['name']}/{target}", argv, command.get("stdout", "text"), command.get("files", [])))
    for case in spec.get("case", []):
        if quick and not case.get("quick", True):
            continue
        cases.append(Case(case["name"], [substitute(t) for t in shlex.split(case["args"])], case.get("stdout", "text"),
                          case.get("files", [])))
    names = [c.name for c in cases]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise SetupError(f"{cases_path}: duplicate case names: {', '.join(duplicates)}")
    python_calls = [(p["name"], substitute(p["call"])) for p in spec.get("python", []) if not quick or p.get("quick", True)]
    return cases, python_calls


RUN_TIMEOUT_S = 900


def run_process(argv, cwd, stdout, stderr, env=None):
    """(exit status or "timeout", CPU seconds of the process and its threads)."""
    process = subprocess.Popen(argv, cwd=cwd, stdout=stdout, stderr=stderr, stdin=subprocess.DEVNULL, env=env)
    deadline = time.monotonic() + RUN_TIMEOUT_S
    timed_out = False
    while True:
        pid, wait_status, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() > deadline:
            process.kill()
            timed_out = True
            pid, wait_status, usage = os.wait4(process.pid, 0)
            break
        time.sleep(0.005)
    process.returncode = os.waitstatus_to_exitcode(wait_status)  # reaped: Popen must not wait again
    return ("timeout" if timed_out else process.returncode), usage.ru_utime + usage.ru_stime


def run_case(executable, case, directory):
    """Runs one case in its own directory; returns (exit status, CPU seconds)."""
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "stdout"), "wb") as out, open(os.path.join(directory, "stderr"), "wb") as err:
        status, seconds = run_process([executable] + case.argv, directory, out, err)
    with open(os.path.join(directory, "status"), "w") as f:
        f.write(f"{status}\n{shlex.join([executable] + case.argv)}\n")
    return status, seconds


def read(path):
    with open(path, "rb") as f:
        return f.read().decode("utf-8", "replace")


def first_message(stderr):
    """The first line of standard error that is not an info or debug log line (the error cases
    run with -q, so this is their first line)."""
    lines = [l for l in stderr.splitlines() if not l.startswith(("coldgas: info:", "coldgas: debug:"))]
    return lines[0] if lines else ""


def compare_case(case, dir_a, dir_b, status_a, status_b, storage):
    out = []
    if status_a != status_b:
        out.append(f"exit status {status_a} vs {status_b}")
    err_a, err_b = read(os.path.join(dir_a, "stderr")), read(os.path.join(dir_b, "stderr"))
    if status_a != 0 or status_b != 0:
        out.extend(compare_text(first_message(err_a), first_message(err_b), "stderr's first line"))
    # Warnings are outputs too (the JSON's `warnings` holds the same): compared on every run.
    warnings_a = "".join(l for l in err_a.splitlines(keepends=True) if "warning:" in l)
    warnings_b = "".join(l for l in err_b.splitlines(keepends=True) if "warning:" in l)
    out.extend(compare_text(warnings_a, warnings_b, "stderr's warnings"))
    if case.stdout != "ignore":
        text_a, text_b = read(os.path.join(dir_a, "stdout")), read(os.path.join(dir_b, "stdout"))
        if case.stdout == "json" and (text_a.strip() or text_b.strip()):
            out.extend(compare_json_text(text_a, text_b, "stdout"))
        else:
            out.extend(compare_text(text_a, text_b, "stdout"))
    for name in case.files:
        path_a, path_b = os.path.join(dir_a, name), os.path.join(dir_b, name)
        exists_a, exists_b = os.path.isfile(path_a), os.path.isfile(path_b)
        if not exists_a or not exists_b:
            if exists_a != exists_b:
                out.append(f"{name}: {'missing' if exists_a else 'extra'} in B")
            continue
        kind = OUTPUT_KINDS.get(os.path.splitext(name)[1], "text")
        try:
            if kind == "hdf5":
                out.extend(compare_hdf5(path_a, path_b, name, storage))
            elif kind == "json":
                out.extend(compare_json_text(read(path_a), read(path_b), name))
            else:
                out.extend(compare_text(read(path_a), read(path_b), name, kind))
        except OSError as error:
            out.append(f"{name}: cannot read: {error}")
    return out


# ---------------------------------------------------------------------------------------------
# Python
# ---------------------------------------------------------------------------------------------
def to_plain(value):
    """What the module returned, as JSON-able data: arrays by dtype, shape and bytes."""
    if isinstance(value, dict):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, (np.ndarray, np.generic)):
        array = np.asarray(value)
        if array.dtype.kind == "O":
            return {"__ndarray__": {"dtype": "object", "shape": list(array.shape),
                                    "values": [to_plain(v) for v in array.reshape(-1).tolist()]}}
        return {"__ndarray__": {"dtype": array.dtype.str, "shape": list(array.shape),
                                "hex": np.ascontiguousarray(array).tobytes().hex()}}
    if isinstance(value, float):
        return {"__ndarray__": {"dtype": "<f8", "shape": [], "hex": np.float64(value).tobytes().hex()}} \
            if value != value else value  # NaN: keep its bits; other floats print exactly (repr)
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if value is None or isinstance(value, (bool, int, str)):
        return value
    return repr(value)


def python_dump(output, calls_file):
    """Runs inside the build's Python (PYTHONPATH=its module): every call, its result or error."""
    import coldgas  # noqa: the module of PYTHONPATH
    with open(calls_file) as f:
        calls = json.load(f)
    results = {"__module__": os.path.dirname(os.path.abspath(coldgas.__file__))}
    for name, expression in calls:
        try:
            results[name] = {"result": to_plain(eval(expression, {"coldgas": coldgas, "np": np}))}
        except Exception as error:  # the exception type and message are outputs too
            results[name] = {"exception": type(error).__name__, "message": str(error)}
    with open(output, "w") as f:
        json.dump(results, f, indent=1)
    return 0


def run_python(module_dir, calls, directory):
    os.makedirs(directory, exist_ok=True)
    calls_file = os.path.join(directory, "calls.json")
    with open(calls_file, "w") as f:
        json.dump(calls, f)
    env = dict(os.environ, PYTHONPATH=os.path.abspath(module_dir))
    dump = os.path.join(directory, "python.json")
    with open(os.path.join(directory, "stdout"), "wb") as out, open(os.path.join(directory, "stderr"), "wb") as err:
        status, seconds = run_process([sys.executable, os.path.abspath(__file__), "--python-dump", dump,
                                       "--python-calls", calls_file], directory, out, err, env)
    if status != 0:
        raise SetupError(f"the Python calls failed in {module_dir} (exit {status}):\n"
                         f"{read(os.path.join(directory, 'stderr'))}")
    with open(dump) as f:
        results = load_json(f.read())
    module = dict(results)["__module__"]
    if os.path.realpath(module) != os.path.realpath(module_dir):
        raise SetupError(f"--python {module_dir}: `import coldgas` found the module in {module} instead")
    return dict(results), seconds


# ---------------------------------------------------------------------------------------------
# Running both builds
# ---------------------------------------------------------------------------------------------
def case_directory(out, side, name):
    return os.path.join(out, side, re.sub(r"[^A-Za-z0-9._+=/-]", "_", name))


def compare_builds(args):
    for path in (args.build_a, args.build_b):
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            print(f"compare_builds: {path}: not an executable", file=sys.stderr)
            return 2
    if bool(args.python_a) != bool(args.python_b):
        print("compare_builds: give both --python-a and --python-b, or neither", file=sys.stderr)
        return 2
    cases, python_calls = expand_cases(args.cases, os.path.abspath(args.inputs), args.quick)
    if args.only:
        only = re.compile(args.only)
        cases = [c for c in cases if only.search(c.name)]
        python_calls = [p for p in python_calls if only.search("python/" + p[0])]
    if args.list:
        for case in cases:
            print(f"{case.name}: coldgas {shlex.join(case.argv)}")
        for name, call in python_calls:
            print(f"python/{name}: {call}")
        return 0
    executables = {"a": os.path.abspath(args.build_a), "b": os.path.abspath(args.build_b)}
    out = os.path.abspath(args.out) if args.out else tempfile.mkdtemp(prefix="coldgas-compare-")
    os.makedirs(out, exist_ok=True)
    started = time.monotonic()
    cpu_seconds = {"a": 0.0, "b": 0.0}
    python_seconds = {"a": 0.0, "b": 0.0}
    timings = []
    same = differ = 0
    log = open(os.path.join(out, "differences.txt"), "w")

    def report(name, differences):
        nonlocal same, differ
        if differences:
            differ += 1
            print(f"DIFFERS  {name}: {differences[0]}")
            for line in differences[1:args.lines]:
                print(f"           {line}")
            if len(differences) > args.lines:
                print(f"           ... {len(differences) - args.lines} more in {log.name}")
            log.write(f"{name}\n" + "".join(f"  {line}\n" for line in differences))
        else:
            same += 1
            print(f"same     {name}")
        sys.stdout.flush()

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        python_futures = None  # first: the longest single runs
        if args.python_a and python_calls:
            python_futures = {side: pool.submit(run_python, module, python_calls, os.path.join(out, side, "python"))
                              for side, module in (("a", args.python_a), ("b", args.python_b))}
        futures = [(case, {side: pool.submit(run_case, executables[side], case, case_directory(out, side, case.name))
                           for side in "ab"}) for case in cases]
        for case, runs in futures:
            (status_a, seconds_a), (status_b, seconds_b) = runs["a"].result(), runs["b"].result()
            cpu_seconds["a"] += seconds_a
            cpu_seconds["b"] += seconds_b
            timings.append((seconds_a, seconds_b, case.name))
            report(case.name, compare_case(case, case_directory(out, "a", case.name), case_directory(out, "b", case.name),
                                           status_a, status_b, args.storage))
        if python_futures:
            (results_a, python_seconds["a"]), (results_b, python_seconds["b"]) = (python_futures["a"].result(),
                                                                                  python_futures["b"].result())
            for name, _ in python_calls:
                differences = []
                compare_json_values(results_a[name], results_b[name], "$", differences)
                report(f"python/{name}", differences)
    log.close()
    with open(os.path.join(out, "timings.txt"), "w") as f:
        f.write("CPU seconds of each run, A and B, the most expensive first\n")
        for seconds_a, seconds_b, name in sorted(timings, reverse=True):
            f.write(f"{seconds_a:8.2f} {seconds_b:8.2f}  {name}\n")
    kept = "removed" if differ == 0 and not args.out and not args.keep else "kept"
    python = f", the Python calls {python_seconds['a']:.0f} s A and {python_seconds['b']:.0f} s B" if python_futures else ""
    print(f"{time.monotonic() - started:.0f} s wall, the runs' CPU {cpu_seconds['a']:.0f} s A and "
          f"{cpu_seconds['b']:.0f} s B{python}; outputs in {out} ({kept})")
    print(f"{same + differ} cases, {same} same, {differ} differ")
    if differ == 0 and not args.out and not args.keep:
        shutil.rmtree(out)
    return 1 if differ else 0


# ---------------------------------------------------------------------------------------------
# Self-test
# ---------------------------------------------------------------------------------------------
def self_test(executable):
    failures = []

    def expect(label, differences, should_differ, must_mention=None):
        ok = bool(differences) == should_differ and (not must_mention or any(must_mention in d for d in differences))
        print(f"{'ok  ' if ok else 'FAIL'} {label}: {differences[0] if differences else 'same'}")
        if not ok:
            failures.append(label)

    with tempfile.TemporaryDirectory(prefix="coldgas-compare-self-test-") as work:
        a, b = os.path.join(work, "a.h5"), os.path.join(work, "b.h5")

        def write(path, change=None):
            with h5py.File(path, "w") as f:
                f.attrs["created_utc"] = np.bytes_(time.strftime("%Y-%m-%dT%H:%M:%SZ") + str(change))
                f.attrs["title"] = np.bytes_("case 8")
                f.attrs["simulation_summary"] = np.bytes_(
                    '{"wall_time_s": %s, "corrections_supported": %s}' % (
                        "0.5" if change != "wall" else "0.7", "1000" if change != "summary" else "999"))
                g = f.create_group("corrections")
                values = np.array([1.0, 2.0, np.nan, 4.0])
                if change == "element":
                    values[1] = np.nextafter(2.0, 3.0)
                if change == "nan":
                    values[3] = np.nan
                if change == "signed_nan":
                    values[2] = -np.nan
                d = g.create_dataset("end_pressure_Pa", data=values)
                d.attrs["unit"] = np.bytes_("Pa" if change != "unit" else "bar")
                g.create_dataset("index", data=np.arange(4, dtype=np.int64 if change != "dtype" else np.int32))
                if change == "extra":
                    g.create_dataset("extra_column", data=values)
                g.create_dataset("error", data=["", "no solution" if change != "vlen" else "no solution!"],
                                 dtype=h5py.string_dtype())
                g.create_dataset("chunked", data=np.arange(100.0), chunks=(10 if change != "chunks" else 20,))

        write(a)
        for change, should_differ, mention in (
                (None, False, None), ("wall", False, None), ("element", True, "element [1]"),
                ("nan", True, "NaN count"), ("signed_nan", True, "element [2]"), ("unit", True, "@unit"),
                ("dtype", True, "HDF5 type"), ("extra", True, "extra in B"),
                ("summary", True, "corrections_supported")):
            write(b, change)
            expect(f"HDF5, {change or 'a copy'} (created_utc differs)", compare_hdf5(a, b, "x.h5"), should_differ, mention)
        write(b, "vlen")
        expect("HDF5, a variable-length string", compare_hdf5(a, b, "x.h5"), True, "/corrections/error")
        write(b, "chunks")
        expect("HDF5, another chunk size", compare_hdf5(a, b, "x.h5"), False)
        expect("HDF5, another chunk size, --storage", compare_hdf5(a, b, "x.h5", storage=True), True, "storage chunks")

        base = '{"total_cost": 406.89212, "criteria": [{"name": "a", "margin": 0.1}], "wall_time_s": 0.01}'
        for label, text, should_differ, mention in (
                ("JSON, a copy", base, False, None),
                ("JSON, wall_time_s changed", base.replace("0.01", "0.02"), False, None),
                ("JSON, one number's last digit", base.replace("406.89212", "406.89213"), True, "$.total_cost"),
                ("JSON, 0.1 printed as 0.10", base.replace("0.1}", "0.10}"), True, "margin"),
                ("JSON, a key missing", base.replace('"total_cost": 406.89212, ', ""), True, "missing in B"),
                ("JSON, key order", '{"criteria": [{"name": "a", "margin": 0.1}], "total_cost": 406.89212, '
                                    '"wall_time_s": 0.01}', True, "order"),
                ("JSON, whitespace only", base.replace(": ", ":"), True, "formatting")):
            expect(label, compare_json_text(base, text, "stdout"), should_differ, mention)
        text = "Tank pressure 159.28 bar\nEnd of life 3.1256 bar\n"
        expect("text, a copy", compare_text(text, text, "stdout"), False)
        expect("text, one digit", compare_text(text, text.replace("3.1256", "3.1257"), "stdout"), True, "line 2")
        expect("text, a line more", compare_text(text, text + "x\n", "stdout"), True, "lines vs")

        if executable:
            executable = os.path.abspath(executable)
            print(f"-- with {executable}")
            cases = [Case("simulate-o/default", ["simulate", os.path.join(TREE, "scenarios", "default.toml"), "-o",
                                                 "run.h5", "--set", "simulation.corrections=50"], "text", ["run.h5"]),
                     Case("size-json/default", ["size", os.path.join(TREE, "scenarios", "default.toml"), "--json"],
                          "json", []),
                     Case("simulate-json/default", ["simulate", os.path.join(TREE, "scenarios", "default.toml"), "--json",
                                                    "--set", "simulation.corrections=50"], "json", []),
                     Case("error/bad-value", ["size", os.path.join(TREE, "scenarios", "default.toml"), "--set",
                                              "design.thrust_N=-1"], "text", [])]
            for case in cases:
                dirs = [os.path.join(work, side, case.name) for side in "ab"]
                statuses = [run_case(executable, case, d)[0] for d in dirs]
                expect(f"{case.name}, run twice (exit {statuses[0]})", compare_case(case, *dirs, *statuses, False), False)
            # One element of one dataset, in a copy.
            run_a = os.path.join(work, "a", "simulate-o/default", "run.h5")
            run_b = os.path.join(work, "b", "simulate-o/default", "run.h5")
            with h5py.File(run_b, "r+") as f:
                column = f["corrections/end_pressure_Pa"]
                values = column[()]
                values[17] = np.nextafter(values[17], np.inf)
                column[...] = values
            expect("real run.h5, /corrections/end_pressure_Pa[17] one ulp up", compare_hdf5(run_a, run_b, "run.h5"),
                   True, "/corrections/end_pressure_Pa: 1 of 50 elements differ, first element [17]")
            # One JSON number, in a copy.
            json_b = os.path.join(work, "b", "size-json/default", "stdout")
            text = read(json_b)
            number = re.search(r'"total_cost": (-?[0-9.eE+-]+)', text)
            changed = text[:number.start(1)] + repr(np.nextafter(float(number.group(1)), np.inf)) + text[number.end(1):]
            expect("real size --json, total_cost one ulp up",
                   compare_json_text(read(os.path.join(work, "a", "size-json/default", "stdout")), changed, "stdout"),
                   True, "$.total_cost")
    print(f"self-test: {'passed' if not failures else 'FAILED: ' + ', '.join(failures)}")
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="See the header of tools/compare_builds.py for what is compared.")
    parser.add_argument("build_a", nargs="?", help="BUILD_A/tools/coldgas")
    parser.add_argument("build_b", nargs="?", help="BUILD_B/tools/coldgas")
    parser.add_argument("--python-a", help="BUILD_A/python: the directory of A's coldgas module")
    parser.add_argument("--python-b", help="BUILD_B/python")
    parser.add_argument("--out", help="where both builds write (default: a temporary directory)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary directory when all is the same")
    parser.add_argument("--only", help="run only the cases whose name matches this regular expression")
    parser.add_argument("--jobs", type=int, default=2, help="runs at once (default 2)")
    parser.add_argument("--quick", action="store_true", help="each command on the first target of each group")
    parser.add_argument("--cases", default=os.path.join(HERE, "compare_cases.toml"), help="the case list")
    parser.add_argument("--inputs", default=TREE, help="the tree whose scenarios/ and tests/data/ are read (default: this one)")
    parser.add_argument("--storage", action="store_true", help="also compare datasets' chunking, filters, fill value")
    parser.add_argument("--lines", type=int, default=5, help="differences printed per case (all in differences.txt)")
    parser.add_argument("--list", action="store_true", help="print the cases and their command lines, run nothing")
    parser.add_argument("--self-test", action="store_true", help="check this script (build_a: a coldgas to use, optional)")
    parser.add_argument("--python-dump", help=argparse.SUPPRESS)
    parser.add_argument("--python-calls", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.python_dump:
        return python_dump(args.python_dump, args.python_calls)
    if args.self_test:
        return self_test(args.build_a)
    if not args.build_a or not args.build_b:
        if args.list:
            args.build_a = args.build_b = sys.executable
        else:
            parser.error("give BUILD_A/tools/coldgas and BUILD_B/tools/coldgas")
    try:
        return compare_builds(args)
    except (SetupError, OSError, tomllib.TOMLDecodeError, KeyError) as error:
        print(f"compare_builds: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
