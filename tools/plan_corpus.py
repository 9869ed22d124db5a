#!/usr/bin/env python3
"""Seeds fuzz/corpus/plan from the shipped scripts and the golden scripts
that plan: each as it is, and mutated in its numbers and clauses so that
most inputs still check clean. Deterministic (seeded)."""
import pathlib, random, re

root = pathlib.Path(__file__).resolve().parent.parent
out = root / "fuzz" / "corpus" / "plan"
out.mkdir(parents=True, exist_ok=True)
rng = random.Random(8)
seeds = sorted((root / "tasks").glob("*.task")) + sorted(
    (root / "tests" / "golden" / "plan").glob("*/*.task"))
number = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(?=\s*(?:m|cm|mm|s|ms|N|kg|deg)\b)")
clauses = [
    " path exponential(alpha 6, m 2)",
    " path exponential(alpha 9, m 3, beta 7, n 2)",
    " with force 20 N",
    " with force ramp 10 N -> 16 N over 0.2 s",
    " in 0.3 s",
    " in 4 s",
]

def mutate(text):
    def scale(m):
        v = float(m.group(1)) * rng.choice([0.5, 0.9, 1.1, 1.5, 2.0])
        return f"{v:.3g}"
    text = number.sub(lambda m: scale(m) if rng.random() < 0.25 else m.group(0), text)
    lines = text.split("\n")
    steps = [i for i, l in enumerate(lines) if re.match(r"\s+(lift|move|rotate|approach|retreat|place)\b", l)]
    for i in rng.sample(steps, min(len(steps), 2)):
        lines[i] = lines[i].rstrip() + rng.choice(clauses)
    return "\n".join(lines)

count = 0
for path in seeds:
    if path.name.startswith(("too_long", "ten_minutes")):
        continue
    text = path.read_text()
    (out / f"{path.stem}.task").write_text(text)
    count += 1
    if path.parent.name in ("tasks", "pass"):
        for k in range(2):
            (out / f"{path.stem}_m{k}.task").write_text(mutate(text))
            count += 1
print(f"{count} inputs in {out}")
