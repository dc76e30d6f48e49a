#!/bin/sh
# signal_when_started.sh SIGNAL FILE COMMAND...: runs COMMAND, sends it SIGNAL as soon as FILE
# exists (or never, if COMMAND ends first), and exits with COMMAND's status. Waiting for a file
# the command writes once it is under way, rather than for a fixed delay, keeps a slow start
# (a loaded machine, a sanitizer build) from outlasting the delay.
signal=$1
file=$2
shift 2
"$@" &
pid=$!
while [ ! -e "$file" ] && kill -0 "$pid" 2>/dev/null; do sleep 0.05; done
kill -s "$signal" "$pid" 2>/dev/null
wait "$pid"
