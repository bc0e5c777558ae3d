#!/usr/bin/env python3
"""Mutation fuzzing of gearquad's inputs: job files, profile CSVs, mesh files and command lines.

Each case mutates one of the example inputs in data/ (or a mesh file written by gearquad
itself), runs the CLI under a timeout and a memory limit, and classifies the outcome:

  clean_error    exit 1 and 'gearquad: error:' on stderr
  usage_error    exit 1 and CLI11's message naming the option ("Run with --help ...")
  unclear_error  a clean error whose message is a machine text ('stol', 'std::...', 'internal')
  accepted       exit 0 and no nan/inf in the outputs
  garbage        exit 0 with nan/inf in an output file
  bad_alloc      std::bad_alloc (or the sanitizer's memory limit): memory not refused before allocating
  crash          killed by a signal
  sanitizer      AddressSanitizer / UndefinedBehaviorSanitizer report
  hang           the timeout expired
  other_exit     any other exit status (e.g. CLI11's 105/106) or exit 1 without the prefix

Only the standard library. Cases are reproducible one by one: case i uses the seed (seed, i);
`--only I` reruns it and keeps its files. Non-clean cases are saved under OUT/findings/CLASS/
with the command (cmd.txt), stderr and the inputs.

  python3 scripts/fuzz_inputs.py --gearquad build/gearquad --cases 300 --out /tmp/fuzz
  python3 scripts/fuzz_inputs.py --gearquad build-asan/gearquad --sanitizer --timeout 120 ...
  python3 scripts/fuzz_inputs.py ... --check   # exit 1 on crash/sanitizer/hang/bad_alloc/garbage
  python3 scripts/fuzz_inputs.py ... --fail-on crash,hang   # the classes that fail (ctest's sample)
"""
import argparse
import collections
import json
import math
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import struct
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DATA = os.path.join(os.path.dirname(HERE), "data")
JOBS = ["paper_pair.toml", "asymmetric.toml", "undercut.toml", "unusual_profile.toml"]

# Numbers that break readers: non-finite, huge, negative, beyond int and int64, tiny.
NUMBERS = ["nan", "inf", "-inf", "+inf", "-nan", "1e308", "-1e308", "1e-308", "0", "-0.0", "-1", "-1.5",
           "0.5", "4294967296", "4294967326", "2147483647", "2147483648", "-2147483649", "9223372036854775807",
           "99999999999999999999", "1e9", "100000", "1e6", "3", "1", "7", "1e-9", "0x7fffffff", "1_000_000"]
CSV_NUMBERS = ["nan", "inf", "-inf", "1e308", "-1e308", "0", "1e-308", "", "abc", "1,2", "0x10", "1e999", "-0"]
INJECT = [
    "[smoothing]\nsweeps = {n}\n", "[smoothing]\ntolerance = {x}\n", "[mesh]\nnseg = {n}\n",
    "[mesh]\ncounts_per_nseg = {{ II = {n}, IV = {n} }}\n", "[section]\nteeth = {n}\n",
    "[[refinement.area]]\nbase = 'point'\ncentre = [{x}, 30]\nradius = 0.5\nlevel = 2\n",
    "[[refinement.area]]\nbase = 'point'\ncentre = [0, 30]\nradius = {x}\nlevel = {n}\n",
    "[[refinement.area]]\nbase = 'polygon'\nlevel = 2\npolygon = [[0, 29], [1, 31], [1, 29], [0, 31]]\n",
    "[[refinement.area]]\nbase = 'polygon'\nlevel = 2\npolygon = [[0, 29], [{x}, 31], [1, 29]]\n",
    "[[refinement.area]]\nbase = 'curve'\ncurve = 'left_fillet'\nt = {x}\ntooth = {n}\nradius = 0.5\nlevel = 2\n",
    "[model]\npenalty = {x}\noverlap = {x}\nfriction = {x}\n", "[model]\ncontact_radius = {x}\ncontact_level = {n}\n",
    "[pair]\ntorque = {x}\ncentre_distance = {x}\n", "[material]\nyoungs_modulus = {x}\npoisson_ratio = {x}\n",
    "[refinement]\nrotation = {x}\nmax_level = {n}\n",
]
TEXT_SUFFIXES = (".inp", ".vtu", ".msh", ".csv", ".json", ".svg")
NONFINITE = re.compile(rb"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])", re.IGNORECASE)
CLI11_USAGE = "Run with --help for more information."


def binary_vtu_nonfinite(data):
    """Whether a .vtu with appended raw data (gearquad's default) holds a non-finite Float32/64
    value; None when the file is not of that kind (then it is searched as text)."""
    at = data.find(b'<AppendedData encoding="raw">')
    if at < 0:
        return None
    head = data[:at]
    start = data.index(b"_", at) + 1
    header = "Q" if b'header_type="UInt64"' in head else "I"
    hsize = struct.calcsize("<" + header)
    for m in re.finditer(rb'<DataArray[^>]*type="(Float32|Float64)"[^>]*offset="(\d+)"', head):
        fmt = "d" if m.group(1) == b"Float64" else "f"
        o = start + int(m.group(2))
        (n,) = struct.unpack_from("<" + header, data, o)
        vals = struct.unpack_from("<%d%s" % (n // struct.calcsize(fmt), fmt), data, o + hsize)
        if not all(math.isfinite(v) for v in vals):
            return True
    return bool(NONFINITE.search(head))


def binary_msh_nonfinite(data):
    """Whether a binary Gmsh 4.1 .msh holds a non-finite node coordinate; None when not binary."""
    m = re.search(rb"\$MeshFormat\n4\.1 1 8\n", data)
    if not m:
        return None
    at = data.find(b"$Nodes\n")
    if at < 0:
        return False
    o = at + len(b"$Nodes\n")
    blocks, _, _, _ = struct.unpack_from("<4Q", data, o)
    o += 32
    for _ in range(blocks):
        _, _, parametric, n = struct.unpack_from("<3iQ", data, o)
        o += 20 + 8 * n  # the block header and the node tags
        vals = struct.unpack_from("<%dd" % (3 * n), data, o)
        o += 24 * n
        if parametric or not all(math.isfinite(v) for v in vals):
            return True  # gearquad writes no parametric nodes
    return bool(NONFINITE.search(data[:m.end()]))


def file_nonfinite(path):
    with open(path, "rb") as fh:
        data = fh.read()
    for check in (binary_vtu_nonfinite, binary_msh_nonfinite):
        found = check(data)
        if found is not None:
            return found
    return bool(NONFINITE.search(data))


def numbers_in(line):
    """Spans of numeric literals in the value part of a TOML line (outside strings/comments)."""
    if "=" not in line or line.lstrip().startswith(("#", "[")):
        return []
    start = line.index("=") + 1
    value = line[start:]
    out = []
    in_str = None
    i = 0
    while i < len(value):
        c = value[i]
        if in_str:
            if c == in_str:
                in_str = None
        elif c in "\"'":
            in_str = c
        elif c == "#":
            break
        else:
            m = re.match(r"[-+]?\d[\d_]*(\.\d+)?([eE][-+]?\d+)?", value[i:])
            if m and (i == 0 or not value[i - 1].isalnum()):
                out.append((start + i, start + i + m.end()))
                i += m.end()
                continue
        i += 1
    return out


class Mutator:
    def __init__(self, rng, data):
        self.r = rng
        self.data = data

    def number(self):
        return self.r.choice(NUMBERS)

    # --- TOML ----------------------------------------------------------------------------
    def toml_number(self, text):
        lines = text.split("\n")
        spots = [(k, s) for k, l in enumerate(lines) for s in numbers_in(l)]
        if not spots:
            return text, "toml_number(none)"
        k, (a, b) = self.r.choice(spots)
        new = self.number()
        old = lines[k][a:b]
        lines[k] = lines[k][:a] + new + lines[k][b:]
        key = lines[k].split("=")[0].strip()
        return "\n".join(lines), f"toml_number {key}: {old} -> {new}"

    def toml_structure(self, text):
        lines = text.split("\n")
        kind = self.r.choice(["delete", "duplicate", "swap", "truncate", "byte", "bytes", "deep", "type", "rename",
                              "header", "crlf", "unterminated", "long"])
        k = self.r.randrange(len(lines))
        if kind == "delete":
            del lines[k]
        elif kind == "duplicate":
            lines.insert(k, lines[k])
        elif kind == "swap":
            j = self.r.randrange(len(lines))
            lines[k], lines[j] = lines[j], lines[k]
        elif kind == "truncate":
            t = "\n".join(lines)
            return t[: self.r.randrange(len(t) + 1)], "toml_truncate"
        elif kind == "byte":
            t = bytearray("\n".join(lines).encode())
            p = self.r.randrange(len(t))
            t[p] = self.r.randrange(256)
            return bytes(t), f"toml_byte at {p}"
        elif kind == "bytes":
            t = "\n".join(lines).encode()
            p = self.r.randrange(len(t))
            junk = bytes(self.r.randrange(256) for _ in range(self.r.randint(1, 16)))
            return t[:p] + junk + t[p:], f"toml_bytes at {p}"
        elif kind == "deep":
            d = self.r.choice([10, 63, 64, 65, 200, 5000, 100000])
            form = self.r.choice(["[", "{", "dotted", "header", "inline"])
            if form in ("[", "{"):
                o, c = ("[", "]") if form == "[" else ("{ a = ", "}")
                lines.insert(k, "deep = " + o * d + "1" + c * d)
            elif form == "dotted":
                lines.insert(k, "a." * d + "b = 1")
            elif form == "header":
                lines.insert(k, "[" + "a." * d + "b]")
            else:
                lines.insert(k, "x = { " + "a." * d + "b = 1 }")
            return "\n".join(lines), f"toml_deep {d} {form}"
        elif kind == "type":
            spots = [(i, l) for i, l in enumerate(lines) if "=" in l and not l.lstrip().startswith(("#", "["))]
            if spots:
                i, l = self.r.choice(spots)
                key = l.split("=")[0]
                lines[i] = key + "= " + self.r.choice(["'text'", "true", "[]", "{}", "[1, 2, 3]", "{ x = 1 }",
                                                        "1979-05-27T07:32:00Z", "[[1, 2], [3]]", "\"\\u0000\""])
                return "\n".join(lines), f"toml_type {key.strip()}"
        elif kind == "rename":
            spots = [i for i, l in enumerate(lines) if "=" in l and not l.lstrip().startswith(("#", "["))]
            if spots:
                i = self.r.choice(spots)
                lines[i] = "x" + lines[i].lstrip()
        elif kind == "header":
            lines.insert(k, self.r.choice(["[gear1]", "[gear3]", "[[gear1]]", "[mesh.divisions]", "[refinement]",
                                           "[[refinement.area]]", "[a.b.c.d]", "[]", "[[]]"]))
        elif kind == "crlf":
            return "\r\n".join(lines), "toml_crlf"
        elif kind == "unterminated":
            lines.insert(k, "name = \"abc")
        elif kind == "long":
            lines.insert(k, "# " + "x" * self.r.choice([10000, 1000000]))
        return "\n".join(lines), f"toml_{kind} line {k + 1}"

    def toml_inject(self, text):
        snippet = self.r.choice(INJECT).format(n=self.r.choice(NUMBERS[:25]).replace("nan", "2147483647")
                                               .replace("inf", "100000"), x=self.number())
        # Integers where integers are expected: keep {n} an integer-looking value most of the time.
        return text + "\n" + snippet, "toml_inject " + snippet.split("\n")[0] + " " + snippet.split("\n")[1][:40]

    # --- CSV ---------------------------------------------------------------------------
    def csv(self, text):
        lines = text.split("\n")
        body = [i for i, l in enumerate(lines) if l and not l.startswith("#") and not l.startswith("curve")]
        kind = self.r.choice(["number", "number", "round", "delete", "duplicate", "swap", "name", "fields", "header",
                              "shift"])
        k = self.r.choice(body)
        f = lines[k].split(",")
        if kind == "number" and len(f) == 3:
            f[self.r.choice([1, 2])] = self.r.choice(CSV_NUMBERS)
            lines[k] = ",".join(f)
        elif kind == "round":
            d = self.r.choice([3, 4, 5, 6])
            for i in body:
                g = lines[i].split(",")
                if len(g) == 3:
                    lines[i] = f"{g[0]},{float(g[1]):.{d}f},{float(g[2]):.{d}f}"
            return "\n".join(lines), f"csv_round {d}"
        elif kind == "delete":
            del lines[k]
        elif kind == "duplicate":
            lines.insert(k, lines[k])
        elif kind == "swap":
            j = self.r.choice(body)
            lines[k], lines[j] = lines[j], lines[k]
        elif kind == "name":
            f[0] = self.r.choice(["tip", "", "top_land ", "right_fillet", "left_profile"])
            lines[k] = ",".join(f)
        elif kind == "fields":
            lines[k] = lines[k] + self.r.choice([",1", ",", ""]) if self.r.random() < 0.5 else f[0]
        elif kind == "header":
            lines = [l for l in lines if not l.startswith("curve")]
        elif kind == "shift" and len(f) == 3:
            f[1] = repr(float(f[1]) + self.r.choice([1e-7, 1e-5, 1e-3, 0.5, 5.0]))
            lines[k] = ",".join(f)
        return "\n".join(lines), f"csv_{kind} line {k + 1}"

    # --- mesh files ----------------------------------------------------------------------
    def mesh_file(self, text):
        lines = text.split("\n")
        kind = self.r.choice(["number", "number", "count", "truncate", "delete", "byte"])
        k = self.r.randrange(len(lines))
        if kind in ("number", "count"):
            spots = [i for i, l in enumerate(lines) if re.search(r"\d", l)]
            if kind == "count":  # the short lines that declare counts ($Nodes blocks, VTU attributes)
                spots = [i for i in spots if len(lines[i]) < 40] or spots
            k = self.r.choice(spots)
            nums = list(re.finditer(r"[-+]?\d+(\.\d+)?([eE][-+]?\d+)?", lines[k]))
            m = self.r.choice(nums)
            new = self.r.choice(["2000000000", "-1", "0", "nan", "inf", "99999999999999999999", "4294967297", "1e308"])
            lines[k] = lines[k][: m.start()] + new + lines[k][m.end():]
            return "\n".join(lines), f"mesh_{kind} line {k + 1}: {m.group(0)} -> {new}"
        if kind == "truncate":
            t = "\n".join(lines)
            return t[: self.r.randrange(len(t) + 1)], "mesh_truncate"
        if kind == "delete":
            del lines[k]
            return "\n".join(lines), f"mesh_delete line {k + 1}"
        t = bytearray("\n".join(lines).encode())
        p = self.r.randrange(len(t))
        t[p] = self.r.randrange(256)
        return bytes(t), f"mesh_byte at {p}"

    # --- command lines -------------------------------------------------------------------
    def flags(self, sub):
        r = self.r
        v = lambda: r.choice(["-1", "0", "1", "2", "3", "31", "1000000", "4294967297", "2147483648", "nan", "inf",
                              "abc", "1e3", "", "9999999999999999999"])
        x = lambda: r.choice(["nan", "inf", "-inf", "-1", "0", "1e300", "1e8", "0.3", "abc", "1e-300"])
        opts = {"geometry": [["--gear", v], ["--teeth", v], ["--samples", v]],
                "mesh": [["--gear", v], ["--teeth", v], ["--nseg", v], ["--method", lambda: r.choice(["argyris", "x", ""])],
                         ["--colour", lambda: r.choice(["quality", "level", "patch", "x"])], ["--nodes"], ["--no-refine"],
                         ["--no-smooth"]],
                "model": [["--penalty", x], ["--friction", x], ["--nseg", v], ["--dialect", lambda: r.choice(["abaqus", "x"])],
                          ["--method", lambda: r.choice(["argyris", "proposed", "x"])], ["--no-refine"], ["--no-smooth"]]}[sub]
        out = []
        for _ in range(r.randint(1, 3)):
            o = r.choice(opts)
            out.append(o[0])
            if len(o) > 1:
                out.append(o[1]())
        return out


def run(cmd, cwd, timeout, mem_mb, sanitizer):
    env = dict(os.environ)
    if sanitizer:
        env["ASAN_OPTIONS"] = f"detect_leaks=0:exitcode=86:hard_rss_limit_mb={mem_mb}:allocator_may_return_null=1"
        env["UBSAN_OPTIONS"] = "exitcode=87:print_stacktrace=1:halt_on_error=1"

    def limits():
        os.setsid()
        if not sanitizer:  # ASan reserves terabytes of address space: RLIMIT_AS would stop it at start
            resource.setrlimit(resource.RLIMIT_AS, (mem_mb << 20, mem_mb << 20))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    t0 = time.time()
    p = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=limits)
    try:
        out, err = p.communicate(timeout=timeout)
        hung = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)  # the process group this case started, nothing else
        out, err = p.communicate()
        hung = True
    return p.returncode, out, err, hung, time.time() - t0


UNCLEAR = re.compile(r"\bsto[ildf]\b|\bstoul?l?\b|std::|\binternal\b|vector::|_M_|^[a-z_]+$", re.IGNORECASE)


def classify(rc, err, hung, outdir, stdout=b""):
    e = err.decode(errors="replace")
    if hung:
        return "hang", ""
    if "bad_alloc" in e or "hard rss limit" in e or "out of memory" in e.lower() or "allocation-size-too-big" in e:
        return "bad_alloc", ""  # before the sanitizer test: ASan reports its memory limit itself
    if "AddressSanitizer" in e or "runtime error:" in e or "LeakSanitizer" in e or rc in (86, 87):
        return "sanitizer", ""
    if rc is not None and rc < 0:
        return "crash", signal.Signals(-rc).name if -rc in [s.value for s in signal.Signals] else str(rc)
    # Exit 3: `gearquad quality` measured a mesh and found it invalid (inverted elements).
    if rc in (1, 3) and "gearquad: error:" in e:
        msg = e.split("gearquad: error:", 1)[1].strip().split("\n")[0]
        return ("unclear_error" if UNCLEAR.search(msg) else "clean_error"), ""
    # Exit 1 with CLI11's message naming the option: a usage error, as the README says.
    if rc == 1 and e.rstrip().endswith(CLI11_USAGE) and "gearquad: error:" not in e:
        return "usage_error", ""
    if rc == 0:
        bad = []
        for root, _, files in os.walk(outdir):
            for f in files:
                if f.endswith(TEXT_SUFFIXES) and file_nonfinite(os.path.join(root, f)):
                    bad.append(f)
        if NONFINITE.search(stdout):
            bad.append("stdout")
        return ("garbage", ",".join(sorted(bad))) if bad else ("accepted", "")
    return "other_exit", f"exit {rc}"


def make_case(i, args, base_files):
    """(command line, files to write {name: bytes}, description) of case i."""
    r = random.Random(f"{args.seed}:{i}")
    m = Mutator(r, args.data)
    files = {}
    kind = r.choices(["toml", "inject", "csv", "mesh", "flags"], weights=[40, 15, 15, 15, 15])[0]
    job = r.choice(JOBS)
    read = lambda n: open(os.path.join(args.data, n), "rb").read().decode()
    files["unusual_profile.csv"] = read("unusual_profile.csv").encode()
    sub = r.choices(["mesh", "geometry", "model", "sweep"], weights=[55, 20, 20, 5])[0]
    extra = []
    if kind == "toml":
        text, desc = m.toml_number(read(job)) if r.random() < 0.55 else m.toml_structure(read(job))
    elif kind == "inject":
        text, desc = m.toml_inject(read(job))
    elif kind == "csv":
        job = "unusual_profile.toml"
        text = read(job)
        csv, desc = m.csv(read("unusual_profile.csv"))
        files["unusual_profile.csv"] = csv.encode()
        sub = r.choice(["mesh", "geometry"])
    elif kind == "mesh":
        name = r.choice(sorted(base_files))
        t, desc = m.mesh_file(base_files[name].decode())
        files[name] = t if isinstance(t, bytes) else t.encode()
        cmd = [args.gearquad, "quality", name] + (["--json"] if r.random() < 0.5 else []) + \
              (["--elements", "out/elements.csv"] if r.random() < 0.3 else [])
        return cmd, files, f"{name}: {desc}"
    else:
        text, desc = read(job), "flags"
        if sub == "model":
            job = "paper_pair.toml"
            text = read(job)
        if sub != "sweep":
            extra = m.flags(sub)
            desc = "flags " + " ".join(extra)
    files["job.toml"] = text if isinstance(text, bytes) else text.encode()
    if sub == "sweep":  # two small base meshes, one or two threads (never many on a shared machine)
        files["out/.keep"] = b""  # sweep writes one file into an existing directory
        name = r.choice(["nseg", "teeth", "pressure_angle", "profile_shift", "section_teeth"])
        rng = r.choice(["1:2:1", "20:21:1", "0:0.5:0.25", "1:2:0", "2:1:1", "nan:1:1", "1:inf:1", "1:2:1e-9", "x"])
        return ([args.gearquad, "sweep", "job.toml", "--vary", f"{name}={rng}", "--jobs", r.choice(["1", "2"]),
                 "-o", "out/sweep.csv"], files, f"{job} sweep: {desc} --vary {name}={rng}")
    cmd = [args.gearquad, sub, "job.toml", "-o", "out"] + extra
    return cmd, files, f"{job} {sub}: {desc}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gearquad", required=True)
    ap.add_argument("--data", default=DEFAULT_DATA)
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", type=int, help="run case I only and keep its directory")
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--mem", type=int, default=2048, help="memory limit in MB (ulimit -v; RSS limit under ASan)")
    ap.add_argument("--out", default="/tmp/gearquad_fuzz")
    ap.add_argument("--sanitizer", action="store_true", help="the binary is built with ASan/UBSan")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 when a case is a crash, sanitizer report, hang, bad_alloc or garbage")
    ap.add_argument("--fail-on", help="comma-separated classes that make the exit status 1 (implies --check)")
    ap.add_argument("--json", help="write the per-case results here")
    args = ap.parse_args()
    args.gearquad = os.path.abspath(args.gearquad)
    args.data = os.path.abspath(args.data)
    shutil.rmtree(args.out, ignore_errors=True)
    os.makedirs(args.out)

    # Mesh files for `gearquad quality`, written by gearquad itself (as text: the mutators edit lines).
    seed_dir = os.path.join(args.out, "seed_meshes")
    subprocess.run([args.gearquad, "mesh", os.path.join(args.data, "paper_pair.toml"), "--teeth", "1", "--ascii", "-o", seed_dir],
                   check=True, stdout=subprocess.DEVNULL, timeout=max(120, args.timeout))
    subprocess.run([args.gearquad, "model", os.path.join(args.data, "paper_pair.toml"), "--no-refine", "-o", seed_dir + "_model"],
                   check=True, stdout=subprocess.DEVNULL, timeout=max(120, args.timeout))
    base_files = {n: open(os.path.join(seed_dir, n), "rb").read() for n in ("mesh.msh", "mesh.vtu")}
    base_files["model.inp"] = open(os.path.join(seed_dir + "_model", "model.inp"), "rb").read()

    cases = [args.only] if args.only is not None else range(args.cases)
    results = []
    by_class = collections.Counter()
    by_kind = collections.defaultdict(collections.Counter)
    t_start = time.time()
    for i in cases:
        cmd, files, desc = make_case(i, args, base_files)
        d = os.path.join(args.out, f"case{i:05d}")
        os.makedirs(d)
        for n, b in files.items():
            os.makedirs(os.path.dirname(os.path.join(d, n)), exist_ok=True)
            with open(os.path.join(d, n), "wb") as f:
                f.write(b)
        rc, out, err, hung, dt = run(cmd, d, args.timeout, args.mem, args.sanitizer)
        cls, note = classify(rc, err, hung, os.path.join(d, "out"), out)
        by_class[cls] += 1
        by_kind[desc.split(":")[0].split(" ")[-1] if "quality" not in cmd else "quality"][cls] += 1
        e = err.decode(errors="replace").strip()
        results.append({"case": i, "class": cls, "note": note, "desc": desc, "exit": rc, "seconds": round(dt, 2),
                        "stderr": e[-600:], "cmd": " ".join(cmd[1:])})
        if cls not in ("clean_error", "accepted") or args.only is not None:
            keep = os.path.join(args.out, "findings", cls, f"case{i:05d}")
            shutil.copytree(d, keep, ignore=shutil.ignore_patterns("out"))
            with open(os.path.join(keep, "cmd.txt"), "w") as f:
                f.write(f"cd {keep} && {' '.join(cmd)}\n# {desc}\n# exit {rc} {note}\n")
            with open(os.path.join(keep, "stderr.txt"), "w") as f:
                f.write(e)
            print(f"[{cls}] case {i}: {desc} -> {note or ''} {e.splitlines()[-1][:200] if e else ''}", flush=True)
        if args.only is None:
            shutil.rmtree(d)
    total = time.time() - t_start
    print(f"\n{len(results)} cases in {total:.0f} s (seed {args.seed}, timeout {args.timeout} s, memory {args.mem} MB"
          f"{', sanitizers' if args.sanitizer else ''})")
    for cls, n in by_class.most_common():
        print(f"  {cls:14s} {n}")
    print("by command:", {k: dict(v) for k, v in by_kind.items()})
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"classes": by_class, "cases": results}, f, indent=1)
    fail_on = args.fail_on.split(",") if args.fail_on else ["crash", "sanitizer", "hang", "bad_alloc", "garbage"]
    failing = sum(by_class[c] for c in fail_on)
    if (args.check or args.fail_on) and failing:
        print(f"FAILED: {failing} cases in {', '.join(fail_on)}; reproduce with --seed {args.seed} --only CASE "
              f"(inputs under {os.path.join(args.out, 'findings')})")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
