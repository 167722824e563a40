#!/usr/bin/env python3
"""A fake bot for the protocol conformance test (tests/control/protocol_test.cpp).

fake_bot.py MODE TRANSCRIPT [TICK]
Appends every message it receives to TRANSCRIPT (one line each) and answers by MODE:
  walk          move "n" every tick, throw "e" whenever its cooldown is 0 (never fails)
  compact       walk, with compact ticks asked for in the hello answer
  exit          at tick TICK exit with status 0 (an early exit, not a crash)
  badticks      answer the hello with "ticks": "binary"
  malformed     at tick TICK answer '{"move": ' (not JSON)
  unknown       at tick TICK answer {"move": "n", "jump": true}
  badmove       at tick TICK answer {"move": "up"}
  nomove        at tick TICK answer {"throw": "e"}
  notobject     at tick TICK answer [1, 2]
  timeout       at tick TICK sleep 30 s instead of answering
  crash         at tick TICK exit with status 3
  segv          at tick TICK kill itself with SIGSEGV
  longline      at tick TICK answer a line of 100000 spaces and a move
  badprotocol   answer the hello with protocol 2
  nohello       exit at once, before the hello
  grandchild    start `sleep 300` (its pid goes to TRANSCRIPT.child), then walk; at tick TICK hang
Writes its stderr lines ("fake bot: ...") to the log, as a bot would.
"""
import json
import os
import signal
import subprocess
import sys
import time

mode, transcript = sys.argv[1], sys.argv[2]
at = int(sys.argv[3]) if len(sys.argv) > 3 else 5
log = open(transcript, "a")
sys.stderr.write("fake bot: mode %s\n" % mode)
sys.stderr.flush()
if mode == "nohello":
    sys.exit(0)
if mode == "grandchild":
    child = subprocess.Popen(["sleep", "300"])
    with open(transcript + ".child", "w") as f:
        f.write(str(child.pid))


def answer(obj):
    sys.stdout.write((obj if isinstance(obj, str) else json.dumps(obj)) + "\n")
    sys.stdout.flush()


for line in sys.stdin:
    log.write(line)
    log.flush()
    msg = json.loads(line)
    kind = None if isinstance(msg, list) else msg.get("type")
    if isinstance(msg, list):  # a compact tick: [tick, match, match_tick, self x, y, facing,
        kind = "tick"          # cooldown, ...]
        tick, cooldown = msg[0], msg[6]
    elif kind == "tick":
        tick, cooldown = msg["tick"], msg["self"]["cooldown"]
    if kind == "hello":
        hello = {"protocol": 2 if mode == "badprotocol" else 1, "name": "fake-" + mode}
        if mode == "compact":
            hello["ticks"] = "compact"
        elif mode == "badticks":
            hello["ticks"] = "binary"
        answer(hello)
        continue
    if kind == "reset":
        continue
    ok = {"move": "n"}
    if cooldown == 0:
        ok["throw"] = "e"
    if tick != at or mode in ("walk", "compact"):
        answer(ok)
    elif mode == "malformed":
        answer('{"move": ')
    elif mode == "unknown":
        answer({"move": "n", "jump": True})
    elif mode == "badmove":
        answer({"move": "up"})
    elif mode == "nomove":
        answer({"throw": "e"})
    elif mode == "notobject":
        answer("[1, 2]")
    elif mode in ("timeout", "grandchild"):
        time.sleep(30)
    elif mode == "crash":
        sys.exit(3)
    elif mode == "exit":
        sys.exit(0)
    elif mode == "segv":
        os.kill(os.getpid(), signal.SIGSEGV)
    elif mode == "longline":
        answer(" " * 100000 + json.dumps(ok))
    else:
        answer(ok)
