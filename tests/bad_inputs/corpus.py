#!/usr/bin/env python3
"""The bad-input corpus of issue 13: every case must end by itself with a documented exit code
(0, 1 = I/O or write failure, 2 = bad input or over budget) and a "dodgeball" message, never by a
signal, within TIMEOUT seconds and PEAK_RSS_MB of peak memory (getrusage of the child).

usage: corpus.py PATH_TO_dodgeball [--no-rss]   (--no-rss under ASan: its shadow memory counts)
Prints one line per case: name, exit code, seconds, peak RSS; the worst at the end.
"""
import os
import resource
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib

TIMEOUT = 15.0
PEAK_RSS_MB = 1024

BIN = os.path.abspath(sys.argv[1])
CHECK_RSS = "--no-rss" not in sys.argv[2:]
WORK = tempfile.mkdtemp(prefix="dodge-bad-")
failures = []
results = []


def path(name):
    return os.path.join(WORK, name)


def write(name, data):
    p = path(name)
    with open(p, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return p


def run(args, stdin_cmd=None, stdout=None, signal_after=None):
    """Run the binary, its stdin fed by the shell pipeline `stdin_cmd` (or empty); returns
    (code or -signal, stderr, stdout, seconds, peak RSS in MiB of the binary alone)."""
    out = stdout if stdout is not None else subprocess.PIPE
    start = time.monotonic()
    feeder = None
    stdin = subprocess.DEVNULL
    if stdin_cmd:
        feeder = subprocess.Popen(["sh", "-c", stdin_cmd], stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL)
        stdin = feeder.stdout
    p = subprocess.Popen([BIN] + args, stdin=stdin, stdout=out, stderr=subprocess.PIPE)
    if feeder:
        feeder.stdout.close()  # the binary holds the read end; the feeder dies of SIGPIPE
    err_chunks, out_chunks = [], []
    t_err = threading.Thread(target=lambda: err_chunks.append(p.stderr.read()), daemon=True)
    t_err.start()
    if out == subprocess.PIPE:
        t_out = threading.Thread(target=lambda: out_chunks.append(p.stdout.read()), daemon=True)
        t_out.start()
    if signal_after is not None:
        sig, delay = signal_after
        time.sleep(delay)
        p.send_signal(sig)
    status, rusage = None, None
    while time.monotonic() - start < TIMEOUT:
        pid, st, ru = os.wait4(p.pid, os.WNOHANG)
        if pid != 0:
            status, rusage = st, ru
            break
        time.sleep(0.01)
    if status is None:
        if feeder:
            feeder.kill()
        p.kill()
        _, status, rusage = os.wait4(p.pid, 0)
        secs = time.monotonic() - start
        p.returncode = -9
        return None, "", b"", secs, rusage.ru_maxrss / 1024.0
    p.returncode = 0  # reaped by wait4; keep Popen from waiting again
    secs = time.monotonic() - start
    if feeder:
        feeder.kill()
        feeder.wait()
    t_err.join(5)
    if out == subprocess.PIPE:
        t_out.join(5)
    code = os.waitstatus_to_exitcode(status)
    return (code, b"".join(err_chunks).decode("utf-8", "replace"),
            b"".join(out_chunks), secs, rusage.ru_maxrss / 1024.0)


def case(name, args, expect, stdin_cmd=None, stdout=None, signal_after=None, check=None,
         message=None, parse_error=False):
    """parse_error: the flag parser (CLI11) reports it, as "dodgeball: --flag: ..." (the prefix
    since issue 12); the message must name the flag."""
    code, err, out, secs, rss = run(args, stdin_cmd, stdout, signal_after)
    results.append((name, code, secs, rss, args))
    problems = []
    if code is None:
        problems.append(f"no exit within {TIMEOUT} s (killed)")
    elif code < 0:
        problems.append(f"killed by signal {-code}")
    elif code not in expect:
        problems.append(f"exit {code}, expected {sorted(expect)}")
    if code not in (None, 0) and not parse_error and "dodgeball" not in err:
        problems.append("no 'dodgeball ...' message on stderr")
    # Parser errors start like every other error (issue 12): "dodgeball: --flag: ...".
    if parse_error and not err.startswith("dodgeball: " + args[-2] + ":"):
        problems.append(f"the message does not name {args[-2]}")
    if message is not None and message not in err:
        problems.append(f"stderr lacks {message!r}")
    if CHECK_RSS and rss > PEAK_RSS_MB:
        problems.append(f"peak RSS {rss:.0f} MiB > {PEAK_RSS_MB} MiB")
    if check is not None and not problems:
        why = check(out, err)
        if why:
            problems.append(why)
    status = "ok" if not problems else "FAIL: " + "; ".join(problems)
    print(f"{name:<44} exit {code!s:>4} {secs:6.2f} s {rss:7.1f} MiB  {status}")
    if err and problems:
        print("    stderr: " + err.strip().replace("\n", "\n    "))
    if problems:
        failures.append(name)


def good_save():
    """A small real save made by the binary (paper state, 2 zones)."""
    p = path("good.dbsave")
    if not os.path.exists(p):
        subprocess.run([BIN, "--headless", "--ticks", "200", "--state", "paper", "--zones", "2",
                        "--save", p], check=True, stdout=subprocess.DEVNULL)
    return p


def inflate_bomb():
    """A valid-looking save whose header declares 1 GiB of content: 1 MiB of deflated zeros."""
    raw_len = 1 << 30
    comp = zlib.compressobj(9)
    stored = b"".join(comp.compress(bytes(1 << 20)) for _ in range(1024)) + comp.flush()
    head = b"\x89DBS\r\n\x1a\n" + struct.pack("<HHIQQ", 1, 1, 1, len(stored), raw_len)
    head += struct.pack("<I", zlib.crc32(stored))
    head += struct.pack("<I", zlib.crc32(head))
    return write("bomb.dbsave", head + stored)


def unchanged(p):
    before = open(p, "rb").read()
    return lambda out, err: None if open(p, "rb").read() == before else f"{p} was modified"


def main():
    os.mkdir(path("folder"))
    fifo = path("fifo")
    os.mkfifo(fifo)
    hl = ["--headless"]
    # 1. crashes: folders, devices, endless input, configurations that cannot fit
    case("script is a folder", hl + ["--script", path("folder")], {2}, message="folder")
    case("script is /dev/zero", hl + ["--script", "/dev/zero"], {2}, message="device")
    case("script: 1 GiB of 'e' lines on stdin", hl + ["--script", "-"], {2},
         stdin_cmd="yes e | head -c 1G", message="memory budget")
    case("mdp solve /dev/zero", ["mdp", "solve", "/dev/zero"], {2}, message="device")
    case("mdp solve a folder", ["mdp", "solve", path("folder")], {2}, message="folder")
    case("--arena 200x200 --zones 100", hl + ["--arena", "200x200", "--zones", "100"], {2},
         message="memory budget")
    case("--arena 200x200 --zones 40", hl + ["--arena", "200x200", "--zones", "40"], {2},
         message="memory budget")
    case("--zones 30 --max-memory 256M",
         hl + ["--arena", "100x100", "--zones", "30", "--max-memory", "256M"], {2},
         message="memory budget")
    case("experiment --zones 40",
         ["experiment", "--arena", "200x200", "--zones", "40", "--seeds", "1"], {2},
         message="memory budget")
    # 2. hangs on a named pipe
    case("save info FIFO", ["save", "info", fifo], {2}, message="named pipe")
    case("--headless --save FIFO", hl + ["--ticks", "5", "--save", fifo], {2},
         message="named pipe")
    case("--script FIFO", hl + ["--script", fifo], {2}, message="named pipe")
    case("mdp export --save FIFO", ["mdp", "export", "--save", fifo], {2}, message="named pipe")
    # 3. tiny files, huge costs
    case("mdp: 67108864 states in 42 bytes",
         ["mdp", "solve", write("huge.mdp", "dodgeball-mdp 1\nstates 67108864\nactions 1\n")],
         {2}, message="memory budget")
    case("mdp: 67108864 states + a reward line",
         ["mdp", "solve", write("huge2.mdp", "dodgeball-mdp 1\nstates 67108864\nactions 1\n"
                                             "reward 0 0 1\n")], {2}, message="memory budget")
    case("mdp: 1M states, gamma 1, 100000 sweeps",
         ["mdp", "solve", write("slow.mdp", "dodgeball-mdp 1\nstates 1000000\nactions 1\n"
                                            "gamma 1\nreward 0 0 1\n")], {2},
         message="work budget")
    # At --max-memory 512M the pipe is cut at 64 MiB (at the default, 256 MiB: ~4 s more of
    # reading on a loaded 2-core machine, for the same code path).
    case("mdp: 1 GiB pipe of valid count lines", ["mdp", "solve", "--max-memory", "512M", "-"],
         {2},
         stdin_cmd="printf 'dodgeball-mdp 1\\nstates 10\\nactions 1\\n'; "
         "yes 'count 0 0 1 1' | head -c 1G", message="memory budget")
    bomb = inflate_bomb()
    case("save: 1 MiB inflating to 1 GiB (save info)", ["save", "info", bomb], {2},
         message="memory budget", check=unchanged(bomb))
    case("save: 1 MiB inflating to 1 GiB (--headless)", hl + ["--ticks", "5", "--save", bomb],
         {2}, message="memory budget", check=unchanged(bomb))
    # 4. a save destroyed by following a hint
    save = good_save()
    case("mdp export --save S -o S", ["mdp", "export", "--save", save, "-o", save], {2},
         message="--force", check=unchanged(save))
    other = path("other.dbsave")
    with open(other, "wb") as f:
        f.write(open(save, "rb").read())
    case("mdp export -o ANOTHER_SAVE", ["mdp", "export", "--save", save, "-o", other], {2},
         message="--force", check=unchanged(other))
    case("mdp export -o S --force", ["mdp", "export", "--save", other, "-o", other, "--force"],
         {0}, check=lambda o, e: None if b"\ndodgeball-mdp 1\n" in open(other, "rb").read(4096)
         else "--force did not write the model")
    # 5. headless saves like the game
    term = path("term.dbsave")

    def saved_and_marked(out, err):
        if b'"stopped_by": "SIGTERM"' not in out:
            return "no stopped_by in the summary"
        r = subprocess.run([BIN, "save", "info", term], capture_output=True)
        return None if r.returncode == 0 else "the save does not load: " + r.stderr.decode()
    case("headless SIGTERM saves and exits 0",
         hl + ["--ticks", "1000000000", "--player", "random", "--save", term], {0},
         signal_after=(signal.SIGTERM, 1.0), check=saved_and_marked)
    hup = path("hup.dbsave")
    case("headless SIGHUP saves and exits 0",
         hl + ["--ticks", "1000000000", "--player", "random", "--save", hup], {0},
         signal_after=(signal.SIGHUP, 1.0),
         check=lambda o, e: None if os.path.exists(hup) else "no save written")
    auto = path("auto.dbsave")
    code, _, _, _, _ = run(hl + ["--ticks", "1000000000", "--player", "random", "--save", auto,
                                 "--autosave", "0.5"], signal_after=(signal.SIGKILL, 2.0))
    ok = os.path.exists(auto) and subprocess.run([BIN, "save", "info", auto],
                                                 capture_output=True).returncode == 0
    print(f"{'headless --autosave 0.5, then kill -9':<44} {'ok' if ok else 'FAIL: no save'}")
    if not ok:
        failures.append("autosave")
    # 6. accepted silently before
    case("--seed -1", hl + ["--seed", "-1"], {2}, parse_error=True)
    case("--seed 2^64", hl + ["--seed", "18446744073709551616"], {2}, parse_error=True)
    case("--seed 1e3", hl + ["--seed", "1e3"], {2}, parse_error=True)
    case("--autosave nan", hl + ["--autosave", "nan"], {2}, parse_error=True)
    case("--tps nan", hl + ["--tps", "nan"], {2}, parse_error=True)
    case("--gamma nan", hl + ["--gamma", "nan"], {2}, parse_error=True)
    case("mdp solve --gamma nan", ["mdp", "solve", "--gamma", "nan", save], {2})
    case("--max-memory garbage", hl + ["--max-memory", "lots"], {2}, parse_error=True)
    case("@tps 1e3", hl + ["--script", write("tps.txt", "@tps 1e3\ne\n")], {2},
         message="@tps")
    case("@seed -1", hl + ["--script", write("seed.txt", "@seed -1\ne\n")], {2})
    small_mdp = write("small.mdp", "dodgeball-mdp 1\nstates 2\nactions 1\ncount 0 0 1 1\n"
                                   "reward 0 0 1\n")
    with open("/dev/full", "wb") as full:
        case("save info > /dev/full", ["save", "info", save], {1}, stdout=full)
    with open("/dev/full", "wb") as full:
        case("mdp solve > /dev/full", ["mdp", "solve", small_mdp], {1}, stdout=full)
    with open("/dev/full", "wb") as full:
        case("headless JSON > /dev/full", hl + ["--ticks", "10"], {1}, stdout=full)
    with open("/dev/full", "wb") as full:
        case("mdp export > /dev/full", ["mdp", "export", "--save", save], {1}, stdout=full)
    # 7. limits that disagreed: scripts, flags and saves share one table
    case("@obstacles 300", hl + ["--script", write("obst.txt", "@obstacles 300\ne\n")], {2},
         message="0..200")
    case("@arena 3x1", hl + ["--script", write("arena.txt", "@arena 3x1\ne\n")], {2})
    case("@max-balls 100", hl + ["--script", write("balls.txt", "@max-balls 100\ne\n")], {2})
    case("@cooldown 0", hl + ["--script", write("cool.txt", "@cooldown 0\ne\n")], {2})
    case("@ball-speed 200", hl + ["--script", write("speed.txt", "@ball-speed 200\ne\n")], {2})
    case("@obstacles 200 runs", hl + ["--script", write("o200.txt", "@obstacles 200\ne\n")], {0})
    # and the ordinary bad files
    case("script: binary garbage", hl + ["--script", write("bin.txt", os.urandom(4096))], {2})
    case("script: missing file", hl + ["--script", path("nope.txt")], {2})
    case("save: garbage", ["save", "info", write("garbage.dbsave", os.urandom(4096))], {2})
    case("save: empty", ["save", "info", write("empty.dbsave", b"")], {2})
    case("mdp: garbage", ["mdp", "solve", write("garbage.mdp", os.urandom(4096))], {2})

    worst_t = max(results, key=lambda r: r[2])
    worst_m = max(results, key=lambda r: r[3])
    print(f"slowest: {worst_t[0]} {worst_t[2]:.2f} s; largest: {worst_m[0]} {worst_m[3]:.1f} MiB")
    if failures:
        print(f"FAIL: {len(failures)} case(s): {', '.join(failures)}")
        return 1
    print(f"all {len(results) + 1} cases ok")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    finally:
        subprocess.run(["rm", "-rf", WORK])
