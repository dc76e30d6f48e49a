#!/usr/bin/env python3
"""Validates every kind of JSON file rmdp writes against its schema in docs/schemas/.

Runs the built programs on small tasks of the shipped domains, collects one file of each kind,
validates each against docs/schemas/<kind>.schema.json, and checks that each schema rejects a
mutated copy of that output (a key removed, a wrong value), so that a schema accepting anything
cannot pass. With --metaschema only: checks every schema file against the JSON Schema 2020-12
metaschema and that every schema has an output here (and every output a schema).

usage: validate_outputs.py --source DIR --work DIR --rmdp PATH [--claims PATH]
       validate_outputs.py --source DIR --metaschema
"""

import argparse
import copy
import glob
import json
import os
import shutil
import subprocess
import sys

try:
    import jsonschema
except ImportError:
    sys.exit("python3-jsonschema is missing (Debian: apt-get install python3-jsonschema)")

Validator = jsonschema.Draft202012Validator

# Every schema and, per schema, mutations of a valid document that it must reject.
MUTATIONS = {
    "model": [("del", ["format_version"]), ("set", ["format"], "rmdp-abstraction"),
              ("set", ["states", 0, "goal"], "no"), ("set", ["version"], 1)],
    "abstraction": [("del", ["abstract_states", 0, "sigma"]), ("set", ["state_map", 0], 0),
                    ("set", ["abstract_actions", 0, "alpha"], 0), ("set", ["version"], 1)],
    "abstract-policy": [("del", ["format_version"]), ("set", ["format_version"], 1),
                        ("set", ["states", 0, "actions", 0, "q"], None),
                        ("set", ["abstraction", "semantics"], "loose")],
    "learn-summary": [("del", ["rmdp_version"]), ("set", ["settings", "max_steps"], None),
                      ("set", ["settings", "lambda"], 0.9), ("set", ["version"], "0.2.0"),
                      ("set", ["abstraction", "explore_all"], "yes"),
                      ("set", ["abstraction", "explore_except"], ["has"])],
    "study": [("set", ["format"], "rmdp-study/1"), ("del", ["runs", 0, "id"]),
              ("set", ["seed"], 1)],
    "run": [("set", ["format"], "rmdp-run/1"), ("set", ["settings", "max_steps"], None),
            ("del", ["rmdp_version"]), ("set", ["id"], "not-an-id"),
            ("set", ["results", "num_states"], 4),
            ("set", ["settings", "abstraction", "explore_except"], ["has"])],
    "provenance": [("del", ["rmdp_version"]), ("set", ["shard"], "1"),
                   ("set", ["format_version"], "2")],
    "report": [("del", ["groups", 0, "return"]), ("set", ["format"], "rmdp-report/1"),
               ("set", ["groups", 0, "steps", "early", "n"], -1)],
    "navigation-claims": [("del", ["claims"]), ("set", ["settings", "lambda"], 0.9),
                          ("set", ["settings", "max_steps"], None),
                          ("set", ["variants", 0, "claims", 0, "holds"], "yes")],
    # The same schema, on the summary of a study of several variants (KIND:what names the schema
    # KIND for another kind of document of it).
    "navigation-claims:variants": [("del", ["variants", 1]), ("set", ["format_version"], 1),
                                   ("del", ["variants", 0, "criteria"]),
                                   ("set", ["variants", 1, "column"], "X2")],
}

# A study of two variants: the paper's goals with the domain's defaults and with 10% slip.
NAVIGATION_VARIANTS = 'domain.0.tasks=[{goal=[4,12,81,95,181]},{goal=[4,12,81,95,181],slip="p10"}]'


def schema_file(source, kind):
    return os.path.join(source, "docs", "schemas", kind.split(":")[0] + ".schema.json")


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def check_metaschemas(source):
    files = sorted(glob.glob(os.path.join(source, "docs", "schemas", "*.schema.json")))
    kinds = {os.path.basename(f)[: -len(".schema.json")] for f in files}
    if kinds != {kind.split(":")[0] for kind in MUTATIONS}:
        sys.exit("schemas %s and tested outputs %s differ" % (sorted(kinds), sorted(MUTATIONS)))
    for f in files:
        schema = load(f)
        if schema.get("$schema") != "https://json-schema.org/draft/2020-12/schema":
            sys.exit(f + ": not a JSON Schema draft 2020-12 document")
        try:
            Validator.check_schema(schema)
        except jsonschema.exceptions.SchemaError as e:
            sys.exit(f + ": not a valid schema: " + e.message)
        # A broken schema must be caught by the check above.
        broken = dict(schema, type="no-such-type")
        try:
            Validator.check_schema(broken)
            sys.exit(f + ": the metaschema accepted a broken copy")
        except jsonschema.exceptions.SchemaError:
            pass
        print("ok   " + os.path.relpath(f, source))


def run(args, cwd, allowed=(0,)):
    done = subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, timeout=300)
    if done.returncode not in allowed:
        sys.exit("%s exited %d\n%s%s" % (" ".join(args), done.returncode, done.stdout,
                                         done.stderr))
    return done


def mutate(document, mutation):
    doc = copy.deepcopy(document)
    op, path = mutation[0], mutation[1]
    target = doc
    for key in path[:-1]:
        target = target[key]
    if op == "del":
        del target[path[-1]]
    else:
        target[path[-1]] = mutation[2]
    return doc


def validate(source, kind, path):
    validator = Validator(load(schema_file(source, kind)))
    document = load(path)
    errors = sorted(validator.iter_errors(document), key=lambda e: list(e.path))
    if errors:
        sys.exit("%s does not follow %s.schema.json:\n  %s" % (
            path, kind, "\n  ".join("%s: %s" % (list(e.path), e.message) for e in errors[:10])))
    for mutation in MUTATIONS[kind]:
        if validator.is_valid(mutate(document, mutation)):
            sys.exit("%s.schema.json accepts %s mutated by %s" % (kind, path, mutation))
    print("ok   %-18s %s" % (kind, os.path.basename(os.path.dirname(path)) + "/" +
                             os.path.basename(path)))


STUDY = """
[experiment]
name = "schemas"
seed = 3
runs = 2
episodes = 8
max_steps = 40

[[domain]]
file = "{domain}"
tasks = {{ goal = ["c14", "c34"] }}

[[algorithm]]
name = "sarsa"
algorithm = "sarsa"
epsilon = [0.1, 0.3]
eval_every = 4
save = ["q"]

[[algorithm]]
name = "s2l"
algorithm = "s2l"

[[algorithm]]
name = "reuse"
algorithm = "s2l"
initial_temperature = 10.0
seed_stream = 1000
explore_all = true
explore_except = ["has:pickup"]
transfer = {{ from = "s2l", tasks = "others", vary = ["goal"] }}
"""

# A model with terminal states, whose export marks them (docs/dsl.md's "Terminal" example).
FUEL = """domain fuel;
type cell;
type level;
constants { 0..3 : cell; f0, f1, f2, f3 : level; }
fluent at(cell), fuel(level);
static next(cell, cell), less(level, level);
facts { next(0, 1); next(1, 2); next(2, 3); less(f1, f0); less(f2, f1); less(f3, f2); }
action drive {
  pre {| at(C), next(C, N), fuel(F), less(F, G) |};
  outcome 0.8 { add at(N), fuel(G); del at(C), fuel(F); }
  outcome 0.2 { add fuel(G); del fuel(F); }
}
reward 10 when {| at(3) |};
reward -1 on drive;
goal {| at(3) |};
terminal {| fuel(f0) |};
initial { 1: at(0), fuel(f3); }
"""

# The navigation study of the paper, cut down to seconds: the claims check needs its parts.
NAVIGATION_SETTINGS = ["experiment.runs=2", "experiment.episodes=6",
                       "algorithm.abs_active.eval_every=3", "algorithm.abs_passive.eval_every=3"]


def produce(source, work, rmdp, claims):
    """Runs the programs; returns [(kind, path)]."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    domains = os.path.join(source, "domains")
    keys_doors = os.path.join(domains, "keys_doors.rmdp")
    out = []

    run([rmdp, "compile", os.path.join(domains, "blocksworld.rmdp"), "-o", "model.json"],
        work)
    out.append(("model", "model.json"))
    with open(os.path.join(work, "fuel.rmdp"), "w", encoding="utf-8") as f:
        f.write(FUEL)
    run([rmdp, "compile", "fuel.rmdp", "-o", "model-terminal.json"], work)
    if sum(1 for s in load(os.path.join(work, "model-terminal.json"))["states"]
           if s.get("terminal")) != 3:
        sys.exit("model-terminal.json: expected 3 terminal states")
    out.append(("model", "model-terminal.json"))
    # Several supertypes: the "supertypes" form of a type.
    with open(os.path.join(work, "lift.rmdp"), "w", encoding="utf-8") as f:
        f.write("domain lift;\ntype place; type landing < cell, level; type cell < place;\n"
                "type level < place;\nconstants { c1 : cell; l1, l2 : landing; }\n"
                "fluent at(place);\naction ride(level);\n"
                "action ride(To: level) { pre {| at(F), F \\== To |}; "
                "outcome 1 { add at(To); del at(F); } }\n"
                "goal {| at(l2) |};\ninitial { 1: at(l1); }\n")
    run([rmdp, "compile", "lift.rmdp", "-o", "lift-model.json"], work)
    out.append(("model", "lift-model.json"))

    # Plain substitution: not a partition (exit 1), so the verification has a counterexample.
    run([rmdp, "abstract", keys_doors, "--verify", "--format", "json", "-o",
         "abstraction.json"], work, allowed=(1,))
    out.append(("abstraction", "abstraction.json"))

    run([rmdp, "learn", keys_doors, "--algo", "s2l", "--episodes", "5", "--runs", "2",
         "--no-progress", "--save-abstract-policy", "policy.json", "-o", "learn"], work)
    out.append(("learn-summary", "learn/summary.json"))
    # Every abstract action explored, less those of an exclusion: the two settings' own shapes.
    run([rmdp, "learn", keys_doors, "--algo", "passive", "--episodes", "3", "--runs", "1",
         "--no-progress", "--explore-all", "--explore-except", "has:pickup", "-o",
         "learn-explore"], work)
    out.append(("learn-summary", "learn-explore/summary.json"))
    out.append(("abstract-policy", "policy.json"))

    with open(os.path.join(work, "study.toml"), "w", encoding="utf-8") as f:
        f.write(STUDY.format(domain=keys_doors))
    run([rmdp, "run", "study.toml", "-o", "study", "--no-progress"], work)
    out.append(("study", "study/study.json"))
    runs = sorted(glob.glob(os.path.join(work, "study", "runs", "*", "run.json")))
    with_sources = [r for r in runs if load(r)["sources"]]
    if not runs or not with_sources:
        sys.exit("the study has no runs, or none with sources")
    for record in (runs[0], with_sources[0]):
        out.append(("run", os.path.relpath(record, work)))
        out.append(("provenance", os.path.relpath(
            os.path.join(os.path.dirname(record), "provenance.json"), work)))
    policies = glob.glob(os.path.join(work, "study", "runs", "*", "abstract_policy.json"))
    if not policies:
        sys.exit("the study saved no abstract policy")
    out.append(("abstract-policy", os.path.relpath(policies[0], work)))

    run([rmdp, "report", "study", "-o", "report", "--no-figures"], work)
    out.append(("report", "report/summary.json"))

    if claims:
        navigation = os.path.join(source, "examples", "navigation", "navigation.toml")
        args = [rmdp, "run", navigation, "-o", "navigation", "--no-progress"]
        for setting in NAVIGATION_SETTINGS:
            args += ["--set", setting]
        run(args, work)
        # Exit 4: a claim of the paper is not reproduced on so few episodes.
        run([claims, "navigation", "-o", "claims", "--no-plots"], work, allowed=(0, 4))
        out.append(("navigation-claims", "claims/summary.json"))
        variants = [rmdp, "run", navigation, "-o", "variants", "--no-progress"]
        run(variants + args[len(variants):] + ["--set", NAVIGATION_VARIANTS], work)
        run([claims, "variants", "-o", "variants-claims", "--no-plots"], work, allowed=(0, 4))
        out.append(("navigation-claims:variants", "variants-claims/summary.json"))
        out.append(("navigation-claims", "variants-claims/slip=p10/summary.json"))
    return [(kind, os.path.join(work, path)) for kind, path in out]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source", required=True)
    parser.add_argument("--work")
    parser.add_argument("--rmdp")
    parser.add_argument("--claims")
    parser.add_argument("--metaschema", action="store_true")
    a = parser.parse_args()
    if a.metaschema:
        check_metaschemas(a.source)
        return
    outputs = produce(a.source, a.work, a.rmdp, a.claims)
    for kind, path in outputs:
        validate(a.source, kind, path)
    missing = set(MUTATIONS) - {kind for kind, _ in outputs}
    if missing:
        sys.exit("no output validated against " + ", ".join(sorted(missing)))


if __name__ == "__main__":
    main()
