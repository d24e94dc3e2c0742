#!/usr/bin/env bash
# check.sh EXIT STDOUT_REGEX STDERR_REGEX CMD ARGS...
# Runs CMD, then checks its exit status and that stdout/stderr match the (extended) regexes;
# an empty regex means "not checked". Prints what it saw on failure.
set -u
want_exit=$1 want_out=$2 want_err=$3
shift 3
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$@" >"$out" 2>"$err"
got=$?
fail=0
if [ "$got" != "$want_exit" ]; then echo "exit status $got, expected $want_exit"; fail=1; fi
if [ -n "$want_out" ] && ! grep -Eq -- "$want_out" "$out"; then echo "stdout does not match: $want_out"; fail=1; fi
if [ -n "$want_err" ] && ! grep -Eq -- "$want_err" "$err"; then echo "stderr does not match: $want_err"; fail=1; fi
if [ "$fail" != 0 ]; then
  echo "--- command: $*"; echo "--- stdout:"; head -c 4000 "$out"; echo "--- stderr:"; head -c 4000 "$err"
  exit 1
fi
exit 0
