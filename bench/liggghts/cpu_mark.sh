#!/bin/sh
# Appends the CPU time (user + system, seconds) of the LIGGGHTS process that runs this script
# (through its `shell` command) to the file $1: push.in marks the start and end of the timed run.
p=$$
while [ "$p" -gt 1 ] && [ "$(cat /proc/"$p"/comm)" != liggghts ]; do
  p=$(awk '{ print $4 }' /proc/"$p"/stat)
done
awk -v hz="$(getconf CLK_TCK)" '{ printf "%.3f\n", ($14 + $15) / hz }' /proc/"$p"/stat >>"$1"
