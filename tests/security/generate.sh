# Inputs of the attack regression corpus that are too large to commit, or that are not plain files
# (FIFOs, devices, symbolic links), written at test time; and extra checks of the files a case
# leaves. Sourced by run_case.sh: setup_<case> runs in the case's empty working folder before the
# program (after cases/<case>.* were copied there), check_<case> <exit code> after it (non-zero:
# the case fails, with its output as the reason). $WORK and $MARKER are set.
# shellcheck shell=bash

# domain_with KB GOAL: a small valid domain (3 cells in a row) whose kb block is KB and whose
# goal is GOAL; the payloads of the cases go into one or the other.
domain_with() {
  cat <<EOF
domain attack;
type cell;
constants { c1..c3 : cell; }
fluent at(cell);
static adjacent(cell, cell);
action move(cell);
facts { adjacent(c1, c2); adjacent(c2, c3); }
parameter target : cell = c3;
kb {|
$1
|}
action move(To: cell) {
  pre {| at(From), adjacent(From, To) |};
  outcome 1 { add at(To); del at(From); }
}
goal {| $2 |};
initial { 1: at(c1); }
EOF
}

# repeat_text N TEXT: TEXT N times, no separator.
repeat_text() {
  local n="$1" text="$2"
  awk -v n="${n}" -v t="${text}" 'BEGIN { for (i = 0; i < n; i++) printf "%s", t }'
}

# --- deep nesting: 20,000 levels of brackets (libswipl's C stack overflowed at about 15,000) and a
# 100,000-long left-nested operator chain (which overflows further down) ------------------------
readonly NEST=20000
nested() {  # nested OPEN CLOSE: OPEN^n 1 CLOSE^n
  repeat_text "${NEST}" "$1"
  printf '1'
  repeat_text "${NEST}" "$2"
}
plus_chain() { printf '1'; repeat_text 100000 '+1'; }
setup_nest_parens_goal() { domain_with "" "X = $(nested '(' ')'), at(c3)" >input.rmdp; }
setup_nest_compound_goal() { domain_with "" "X = $(nested 'f(' ')'), at(c3)" >input.rmdp; }
setup_nest_list_goal() { domain_with "" "X = $(nested '[' ']'), at(c3)" >input.rmdp; }
setup_nest_plus_goal() { domain_with "" "X = $(plus_chain), at(c3)" >input.rmdp; }
setup_nest_parens_fact() { domain_with "deep($(nested '(' ')'))." "at(c3)" >input.rmdp; }
setup_nest_compound_fact() { domain_with "deep($(nested 'f(' ')'))." "at(c3)" >input.rmdp; }
setup_nest_list_fact() { domain_with "deep($(nested '[' ']'))." "at(c3)" >input.rmdp; }
setup_nest_plus_fact() { domain_with "deep($(plus_chain))." "at(c3)" >input.rmdp; }

# --- includes -----------------------------------------------------------------------------------
setup_include_chain() {  # 5,000 files, each including the next
  local i n=5000
  for ((i = 1; i < n; i++)); do printf 'include "inc%d.rmdp";\n' $((i + 1)) >"inc${i}.rmdp"; done
  printf '// end of the chain\n' >"inc${n}.rmdp"
  { printf 'include "inc1.rmdp";\n'; domain_with "" "at(c3)"; } >input.rmdp
}
setup_include_bomb() {  # 40 files, each including the next twice: 2^40 expansions
  local i n=40
  for ((i = 1; i < n; i++)); do
    printf 'include "bomb%d.rmdp";\ninclude "bomb%d.rmdp";\n' $((i + 1)) $((i + 1)) >"bomb${i}.rmdp"
  done
  printf 'type t%d;\n' "${n}" >"bomb${n}.rmdp"
  { printf 'include "bomb1.rmdp";\n'; domain_with "" "at(c3)"; } >input.rmdp
}
setup_include_fifo() {  # nothing ever writes the FIFO: reading it would block for ever
  mkfifo pipe.rmdp
  { printf 'include "pipe.rmdp";\n'; domain_with "" "at(c3)"; } >input.rmdp
}
setup_kb_include_fifo() {
  mkfifo pipe.pl
  { domain_with "" "at(c3)"; echo 'kb include "pipe.pl";'; } >input.rmdp
}

# --- sizes ----------------------------------------------------------------------------------------
setup_comma_chain() { domain_with "long :- true$(repeat_text 100000 ', true')." "long, at(c3)" >input.rmdp; }
setup_negation_chain() { domain_with "long :- $(repeat_text 100000 '\+ ')fail." "long, at(c3)" >input.rmdp; }
setup_many_kb_blocks() {  # 20,000 kb blocks of one fact each
  domain_with "" "at(c3)" >input.rmdp
  awk 'BEGIN { for (i = 0; i < 20000; i++) printf "kb {| f%d. |}\n", i }' >>input.rmdp
}

# A domain of 2^16 = 65,536 reachable states whose actions use computed outcomes (one query per
# state and action): the engine aborted with "Too many stacked strings" between 50k and 150k.
setup_computed_outcomes_many_states() {
  local i n=16
  {
    echo "domain computed;"
    echo "type bit;"
    printf 'constants { b1..b%d : bit; }\n' "${n}"
    echo "fluent on(bit);"
    echo "action flip(bit);"
    echo "kb {|"
    echo "flip_outcome(B, 1, [on(B)], []) :- \\+ on(B)."
    echo "flip_outcome(B, 1, [], [on(B)]) :- on(B)."
    echo "|}"
    echo "action flip(B : bit) {"
    echo "  outcomes {| flip_outcome(B, Prob, Add, Del) |};"
    echo "}"
    printf 'goal {| '
    for ((i = 1; i <= n; i++)); do printf 'on(b%d)%s' "${i}" "$( ((i < n)) && echo ', ')"; done
    echo ' |};'
    echo "initial { 1: ; }"
  } >input.rmdp
}
# 30 independent switches: 2^30 states.
setup_thirty_switches() {
  {
    echo "domain switches;"
    echo "type switch;"
    echo "constants { s1..s30 : switch; }"
    echo "fluent on(switch);"
    echo "action toggle(switch);"
    echo "action toggle(S : switch) {"
    echo "  pre {| \\+ on(S) |};"
    echo "  outcome 1 { add on(S); }"
    echo "}"
    echo "goal {| fail |};"
    echo "initial { 1: ; }"
  } >input.rmdp
}

# --- outputs --------------------------------------------------------------------------------------
corridor() { cp "${RMDP_SECURITY_CLI_DATA}/corridor.rmdp" corridor.rmdp; }
setup_export_symlink() {
  corridor
  : >real-target.json
  ln -s real-target.json model.json
}
check_export_symlink() {  # either refused or written through the link: the link itself stays
  [[ -L model.json ]] || { echo "model.json is no longer a symbolic link"; return 1; }
}
setup_export_fifo() { corridor; mkfifo model.json; }
check_export_fifo() { [[ -p model.json ]] || { echo "the FIFO model.json was replaced"; return 1; }; }
setup_export_device() {  # a private copy of /dev/null: the real one is never a target of a test
  corridor
  mknod dev-null c 1 3 2>/dev/null || return 77  # not root: skipped
}
check_export_device() { [[ -c dev-null ]] || { echo "the device dev-null was replaced"; return 1; }; }
setup_run_pattern_twice() { :; }
check_run_pattern_twice() {
  local left
  left="$(find . -name '*{run}*' | head -n1)"
  [[ -z "${left}" ]] || { echo "a {run} was not replaced: ${left}"; return 1; }
  (($(find . -name 'p*-*.json' | wc -l) == 2)) || { echo "expected 2 policy files p<r>-<r>.json: $(ls)"; return 1; }
}
# A temporary of a killed run (the writer's `<target>.rmdp.tmp-<pid>-<n>`, pid no longer running): the
# next run that writes the target removes it.
setup_stale_temporaries() {
  corridor
  printf '{"half": ' >model.json.rmdp.tmp-999999999-0
}
