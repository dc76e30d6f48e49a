#!/usr/bin/env python3
"""One numbering of abstract states in every output of `rmdp abstract`: σ from 1.

On keys_doors under plain substitution (not a partition, so the verifier prints a counterexample
naming several σ), checks that the σ numbers of the text listing, of the verifier's
counterexample (in the text, on stderr and in the JSON), of the JSON's abstract_states and
state_map, and of the dot graph's vertices all denote the same abstract states.

usage: check_numbering.py RMDP DOMAIN
"""

import json
import re
import subprocess
import sys


def rmdp(binary, *args):
    done = subprocess.run([binary, "abstract", *args], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=300)
    if done.returncode != 1:  # 1: the verification found no partition, as expected here
        sys.exit("rmdp abstract %s exited %d, expected 1\n%s" % (" ".join(args), done.returncode,
                                                                done.stderr))
    return done


def fail(message):
    sys.exit("numbering: " + message)


def counterexample_sigmas(text):
    """[(number, name)] of the σ a counterexample text names, and the map's σ number."""
    named = [(int(n), name) for n, name in re.findall(r"σ(\d+) = `([^`]*)`", text)]
    mapped = re.search(r"the abstraction map puts it in σ(\d+)\)", text)
    state = re.search(r"state (\d+) `", text)
    if len(named) < 2 or not mapped or not state:
        fail("no counterexample with several abstract states in:\n" + text)
    return named, int(mapped.group(1)), int(state.group(1))


def main():
    binary, domain = sys.argv[1], sys.argv[2]
    text = rmdp(binary, domain, "--verify")
    listing, members = {}, {}
    for n, name, states in re.findall(r"^σ(\d+) = (.*)\n  \|S_σ\| = \d+:([ 0-9]*)$", text.stdout,
                                      re.M):
        listing[int(n)] = name
        members[int(n)] = {int(s) for s in states.split()}
    if sorted(listing) != list(range(1, len(listing) + 1)) or len(listing) < 3:
        fail("the listing does not number σ1 … σ%d: %s" % (len(listing), sorted(listing)))

    for where, output in (("the text", text.stdout), ("stderr", text.stderr)):
        named, mapped, state = counterexample_sigmas(output.split("smallest counterexample:")[-1])
        for n, name in named:
            if listing.get(n) != name:
                fail("%s's counterexample calls σ%d `%s`, the listing calls σ%d `%s`" %
                     (where, n, name, n, listing.get(n)))
        if state not in members[mapped]:
            fail("%s: the map's σ%d of state %d does not list it" % (where, mapped, state))

    j = json.loads(rmdp(binary, domain, "--verify", "--format", "json").stdout)
    by_number = {x["sigma"]: x for x in j["abstract_states"]}
    for n, name in listing.items():
        if by_number.get(n, {}).get("name") != name or set(by_number[n]["members"]) != members[n]:
            fail("the JSON's σ%d is not the listing's σ%d `%s`" % (n, n, name))
    for s, n in enumerate(j["state_map"]):
        if s not in members[n]:
            fail("the JSON's state_map puts state %d in σ%d, whose members lack it" % (s, n))
    named, mapped, state = counterexample_sigmas(j["verification"]["counterexample"])
    for n, name in named:
        if listing.get(n) != name:
            fail("the JSON counterexample calls σ%d `%s`, the listing `%s`" % (n, name, listing.get(n)))
    if j["state_map"][state] != mapped:
        fail("the JSON counterexample's map σ%d of state %d is not its state_map's σ%d" %
             (mapped, state, j["state_map"][state]))
    alphas = [a["alpha"] for a in j["abstract_actions"]]
    if alphas != list(range(1, len(alphas) + 1)):
        fail("the JSON's abstract actions are not numbered α1 …: %s" % alphas)

    dot = rmdp(binary, domain, "--verify", "--format", "dot").stdout
    vertices = re.findall(r'^(\d+)\[label="σ(\d+): (.*) \((\d+)\)"\];$', dot, re.M)
    if len(vertices) != len(listing):
        fail("the dot graph has %d σ vertices, the listing %d" % (len(vertices), len(listing)))
    for vertex, n, name, size in vertices:
        if listing.get(int(n)) != name or int(size) != len(members[int(n)]):
            fail("dot vertex %s is σ%s `%s` (%s), the listing's σ%s is `%s`" %
                 (vertex, n, name, size, n, listing.get(int(n))))
    print("ok   σ1 … σ%d agree in the listing, the counterexample, the JSON and the dot graph"
          % len(listing))


if __name__ == "__main__":
    main()
