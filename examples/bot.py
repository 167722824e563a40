#!/usr/bin/env python3
"""An example dodgeball bot: the external player protocol 1 (docs/PROTOCOL.md), standard library only.

Run it as a player:  build/dodgeball --headless --player cmd:'python3 examples/bot.py'
It reads one JSON object per line on stdin and answers one per line on stdout, each line written
at once (the protocol asks a bot to flush every line).
Kept fast enough for tens of thousands of ticks per second: binary stdin read line by line, the
answers prepared once as bytes and each written with a single os.write (nothing to flush), and
each candidate step's distance computed once.
Its strategy: step off the line of a ball coming at it, keep 4..8 cells from the opponent while
getting in line with it, and throw when it is in line, by the player's facing rule (a ball goes the way it faces).
"""
import json
import os
import random
import sys

MOVES = {"n": (0, -1), "e": (1, 0), "s": (0, 1), "w": (-1, 0)}


class Bot:
    def __init__(self, hello):
        arena = hello["arena"]
        self.width, self.height = arena["width"], arena["height"]
        blocked = {tuple(p) for p in arena["obstacles"]}
        self.open = {(x, y) for x in range(self.width) for y in range(self.height)} - blocked
        self.rng = random.Random(hello["seed"])  # same seed, same games

    def free(self, x, y):
        return (x, y) in self.open

    def line_to(self, a, b):
        """The direction from a to b when they share a row or column with a clear path."""
        if a == b or (a[0] != b[0] and a[1] != b[1]):
            return None
        d = ("s" if b[1] > a[1] else "n") if a[0] == b[0] else ("e" if b[0] > a[0] else "w")
        dx, dy = MOVES[d]
        x, y = a[0] + dx, a[1] + dy
        bx, by = b
        cells = self.open
        while x != bx or y != by:
            if (x, y) not in cells:
                return None
            x, y = x + dx, y + dy
        return d

    def tick(self, obs):
        """The answer to a tick message, as (move, throw) with throw None for no throw."""
        me, opp = obs["self"], obs["opponent"]
        pos, other = me["pos"], opp["pos"]
        px, py = pos
        ox, oy = other
        balls = [b for b in obs["balls"] if b["owner"] == "opponent"]

        def threatened(p):
            for b in balls:
                d = self.line_to(b["pos"], p)
                if d is not None and d == b["dir"]:
                    return True
            return False

        steps = {}  # the free steps: direction -> the cell it leads to
        for d, (dx, dy) in MOVES.items():
            q = [px + dx, py + dy]
            if self.free(q[0], q[1]) and q != other:
                steps[d] = q
        options = list(steps)
        move = "none"
        if balls and threatened(pos):
            safe = [d for d in options if not threatened(steps[d])]
            if safe:
                move = self.rng.choice(safe)
        elif options:
            dist = abs(px - ox) + abs(py - oy)
            if dist > 8 or dist < 4:
                closer = {d: abs(q[0] - ox) + abs(q[1] - oy) for d, q in steps.items()}
                pick = min if dist > 8 else max
                move = pick(options, key=closer.__getitem__)
            else:
                # Get in line (a clear one): shrink the smaller of the two offsets; ties and
                # sometimes any step at random.
                def offset(q):
                    if self.line_to(q, other) is not None:
                        return 0
                    return max(1, min(abs(q[0] - ox), abs(q[1] - oy)))
                offsets = {d: offset(q) for d, q in steps.items()}
                best = min(offsets.values())
                move = self.rng.choice([d for d in options if offsets[d] == best])
                if self.rng.random() < 0.3:
                    move = self.rng.choice(options)
        aim = self.line_to(pos, other)
        if aim is not None and me["cooldown"] == 0:
            # The facing rule: turn to the opponent this tick (or stand if already facing it).
            return (aim if me["facing"] != aim else "none", aim)
        return (move, None)


DIRS = ("n", "e", "s", "w", "none")
# Every answer, prepared once: (move, throw) -> its line.
ANSWERS = {(m, None): (json.dumps({"move": m}) + "\n").encode() for m in DIRS}
ANSWERS.update({(m, t): (json.dumps({"move": m, "throw": t}) + "\n").encode()
                for m in DIRS for t in MOVES})


def main():
    bot = None
    read = sys.stdin.buffer.readline
    parse = json.JSONDecoder().raw_decode  # json.loads without its encoding and space checks
    out = sys.stdout.fileno()
    for line in iter(read, b""):
        msg = parse(line.decode())[0]
        kind = msg.get("type")
        if kind == "tick":
            answer = ANSWERS[bot.tick(msg)]
        elif kind == "hello":
            bot = Bot(msg)
            answer = (json.dumps({"protocol": 1, "name": "example-python"}) + "\n").encode()
        else:
            continue  # a reset: no answer
        while answer:  # one write per line: unbuffered, so nothing waits for a flush
            answer = answer[os.write(out, answer):]


if __name__ == "__main__":
    main()
