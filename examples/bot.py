#!/usr/bin/env python3
"""An example dodgeball bot: the external player protocol 1 (docs/PROTOCOL.md), standard library only.

Run it as a player:  build/dodgeball --headless --player cmd:'python3 examples/bot.py'
It reads one JSON object per line on stdin and answers one per line on stdout, flushing each.
Its strategy: step off the line of a ball coming at it, keep 4..8 cells from the opponent while
getting in line with it, and throw when it is in line, by the player's facing rule (a ball goes the way it faces).
"""
import json
import random
import sys

MOVES = {"n": (0, -1), "e": (1, 0), "s": (0, 1), "w": (-1, 0)}


class Bot:
    def __init__(self, hello):
        arena = hello["arena"]
        self.width, self.height = arena["width"], arena["height"]
        self.blocked = {tuple(p) for p in arena["obstacles"]}
        self.rng = random.Random(hello["seed"])  # same seed, same games

    def free(self, x, y):
        return 0 <= x < self.width and 0 <= y < self.height and (x, y) not in self.blocked

    def line_to(self, a, b):
        """The direction from a to b when they share a row or column with a clear path."""
        if a == b or (a[0] != b[0] and a[1] != b[1]):
            return None
        d = ("s" if b[1] > a[1] else "n") if a[0] == b[0] else ("e" if b[0] > a[0] else "w")
        dx, dy = MOVES[d]
        x, y = a[0] + dx, a[1] + dy
        while (x, y) != tuple(b):
            if not self.free(x, y):
                return None
            x, y = x + dx, y + dy
        return d

    def threatened(self, pos, balls):
        """True when an opponent's ball flies along pos's row or column towards it."""
        for b in balls:
            if b["owner"] != "opponent":
                continue
            d = self.line_to(b["pos"], pos)
            if d is not None and d == b["dir"]:
                return True
        return False

    def tick(self, obs):
        me, opp = obs["self"], obs["opponent"]
        pos, other = me["pos"], opp["pos"]
        balls = obs["balls"]

        def step(d):
            dx, dy = MOVES[d]
            return [pos[0] + dx, pos[1] + dy]

        options = [d for d in MOVES if self.free(*step(d)) and step(d) != other]
        move = "none"
        if self.threatened(pos, balls):
            safe = [d for d in options if not self.threatened(step(d), balls)]
            if safe:
                move = self.rng.choice(safe)
        else:
            dist = abs(pos[0] - other[0]) + abs(pos[1] - other[1])
            def closer(d):
                q = step(d)
                return abs(q[0] - other[0]) + abs(q[1] - other[1])
            if dist > 8 and options:
                move = min(options, key=closer)
            elif dist < 4 and options:
                move = max(options, key=closer)
            elif options:
                # Get in line (a clear one): shrink the smaller of the two offsets; ties and
                # sometimes any step at random.
                def offset(d):
                    q = step(d)
                    if self.line_to(q, other) is not None:
                        return 0
                    return max(1, min(abs(q[0] - other[0]), abs(q[1] - other[1])))
                best = min(offset(d) for d in options)
                move = self.rng.choice([d for d in options if offset(d) == best])
                if self.rng.random() < 0.3:
                    move = self.rng.choice(options)
        answer = {"move": move}
        aim = self.line_to(pos, other)
        if aim is not None and me["cooldown"] == 0:
            # The facing rule: turn to the opponent this tick (or stand if already facing it).
            answer = {"move": aim if me["facing"] != aim else "none", "throw": aim}
        return answer


def main():
    bot = None
    for line in sys.stdin:
        msg = json.loads(line)
        kind = msg.get("type")
        if kind == "hello":
            bot = Bot(msg)
            answer = {"protocol": 1, "name": "example-python"}
        elif kind == "reset":
            continue  # no answer to a reset
        else:
            answer = bot.tick(msg)
        sys.stdout.write(json.dumps(answer) + "\n")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
