#!/usr/bin/env bash
# What an attack found, kept fixed: no command writes over its inputs or keeps nothing, bad
# stores and outputs are refused with what and where, stdio that cannot be written never
# aborts a run, and exported text cannot run as a spreadsheet formula.
set -uo pipefail
cropline="$1"
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
work="$(mktemp -d)"
trap 'chmod -R u+w "$work"; rm -rf "$work"' EXIT
failed=0
# expect STATUS PATTERN -- COMMAND...: the exit status, and a pattern stderr must match.
expect() {
  local status="$1" pattern="$2"
  shift 3
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [[ $got != "$status" ]] || ! grep -qE -- "$pattern" "$work/err"; then
    echo "FAIL: $* exited $got (wanted $status), stderr: $(head -c 300 "$work/err")"
    failed=1
  fi
}
kale="$work/kale.toml"
cp "$root/scenarios/kale_pipeline.toml" "$kale"
sweep="$work/sweep.toml"
sed 's#base = "../../scenarios/examples/#base = "'"$root"'/scenarios/examples/#' \
  "$root/experiments/sweeps/examples.toml" > "$sweep"
"$cropline" batch "$sweep" --db "$work/a.db" >/dev/null 2>&1 || { echo "FAIL: batch"; exit 1; }
before=$(md5sum < "$work/a.db")

# Outputs never go over inputs, stores or folders.
expect 2 "is also an input|is the results store" -- "$cropline" report "$work/a.db" -o "$work/a.db"
[[ $(md5sum < "$work/a.db") == "$before" ]] || { echo "FAIL: report overwrote the store"; failed=1; }
expect 2 "is the scenario" -- "$cropline" run "$kale" --replications 1 --trace "$kale"
cmp -s "$kale" "$root/scenarios/kale_pipeline.toml" || { echo "FAIL: trace overwrote the scenario"; failed=1; }
cp "$work/a.db" "$work/other.db"
expect 2 "is a SQLite database" -- "$cropline" report "$work/a.db" -o "$work/other.db"
expect 2 "is a folder" -- "$cropline" report "$work/a.db" -o "$work"
expect 2 "is the sweep" -- "$cropline" batch "$sweep" --db "$sweep"
expect 2 "a.db is also an input of this command" -- "$cropline" export "$work/a.db" -o "$work/a.db"
expect 2 "is a SQLite database" -- "$cropline" export "$work/a.db" -o "$work/other.db"
expect 2 "--wide is one row per point: it does not combine with --table states" -- \
  "$cropline" export "$work/a.db" --wide --table states

# A store must be a file that keeps what is put in it.
expect 2 "is not a file name" -- "$cropline" batch "$sweep" --db ""
expect 2 "is not a file name" -- "$cropline" batch "$sweep" --db :memory:
expect 2 "a.db-journal is a file of the SQLite database .*a.db: a results store cannot be made" -- \
  "$cropline" batch "$sweep" --db "$work/a.db-journal"
: > "$work/a.db-journal"  # empty, as a journal SQLite has finished with is
expect 2 "a.db-journal is a file of the SQLite database .*a.db: a results store cannot be made" -- \
  "$cropline" batch "$sweep" --db "$work/a.db-journal"
rm "$work/a.db-journal"
expect 2 "a.db-wal is a file of the SQLite database .*a.db" -- \
  "$cropline" report "$work/a.db" -o "$work/a.db-wal"
echo "not a store" > "$work/text.db"
expect 2 "text.db is not a results store" -- "$cropline" export "$work/text.db"
expect 2 "is a folder" -- "$cropline" export "$work"
expect 2 "does not exist" -- "$cropline" report "$work/missing.db" -o "$work/r.html"
expect 2 "is the store being merged into" -- timeout 20 "$cropline" merge "$work/a.db" "$work/a.db"
cp "$work/a.db" "$work/broken.db"
printf 'XXXXXXXXXXXXXXXX' | dd of="$work/broken.db" bs=1 seek=4096 conv=notrunc status=none
expect 2 "broken.db is damaged" -- "$cropline" export "$work/broken.db"

# A finished store reads from a folder nobody may write.
mkdir "$work/ro" && cp "$work/a.db" "$work/ro/" && chmod a-w "$work/ro"
if [[ $(id -u) != 0 ]]; then
  expect 0 "" -- "$cropline" export "$work/ro/a.db"
fi
chmod u+w "$work/ro"

# Output to a full stdout fails; a full stderr never aborts a run.
expect 1 "cannot write to standard output" -- sh -c "exec '$cropline' calibrate > /dev/full"
expect 1 "cannot write to standard output: No space left on device" -- \
  sh -c "exec '$cropline' export '$work/a.db' --table runs > /dev/full"
"$cropline" batch "$sweep" --db "$work/b.db" 2>/dev/full >/dev/null
[[ $? == 0 ]] || { echo "FAIL: a batch with stderr on a full disk did not finish"; failed=1; }
"$cropline" validate "$root/tests/scenarios/malformed/17_zero_replications.toml" 2>/dev/full
[[ $? == 2 ]] || { echo "FAIL: a message to a full stderr changed the exit status"; failed=1; }

# A merge whose input is no store makes no output store.
expect 2 "missing.db does not exist" -- "$cropline" merge "$work/new.db" "$work/a.db" "$work/missing.db"
[[ ! -e "$work/new.db" ]] || { echo "FAIL: a refused merge made its output"; failed=1; }

# An output in a folder that is not there is refused before the work, as bad input.
expect 2 "cannot write $work/no/trace.csv: $work/no does not exist" -- \
  "$cropline" run "$kale" --replications 1 --trace "$work/no/trace.csv"
expect 2 "cannot write $work/kale.toml/g.svg: $work/kale.toml is not a folder" -- \
  "$cropline" schedule "$kale" --gantt "$work/kale.toml/g.svg"

mkfifo "$work/pipe"
expect 2 "pipe is not a regular file \(a device or a pipe\?\)" -- \
  timeout 20 "$cropline" describe "$kale" -o "$work/pipe"

# Times on the command line are held to the clock's range, as a scenario's are.
expect 2 '^cropline: --horizon: "1e300 h" is beyond the longest time cropline represents' -- \
  "$cropline" run "$kale" --horizon "1e300 h"
expect 2 "^cropline: --horizon: \"1e-12 s\" is shorter than the kernel's tick of 1 ns" -- \
  "$cropline" run "$kale" --horizon "1e-12 s"
sed 's/^warmup = "2 min"/warmup = "9e9 s"/' "$kale" > "$work/long_warmup.toml"
expect 2 '^cropline: --horizon: "9e9 s" after the scenario.s warm-up of 9e\+09 s ends beyond' -- \
  "$cropline" run "$work/long_warmup.toml" --horizon "9e9 s"
expect 2 '^cropline: --from: "1e300 h" is beyond the longest time' -- \
  "$cropline" animate "$kale" -o "$work/r.html" --from "1e300 h"
expect 2 '^cropline: --to: "1e20 h" is beyond the longest time' -- \
  "$cropline" animate "$kale" -o "$work/r.html" --to "1e20 h"

# A sweep's base that cannot be read is told at the sweep's key.
cat > "$work/nobase.toml" <<TOML
[sweep]
name = "no base"
[[study]]
base = "$work/no_such_line.toml"
TOML
expect 2 "^$work/nobase.toml:4:8: error: 'base' of study 1: cannot read '$work/no_such_line.toml'" \
  -- "$cropline" validate "$work/nobase.toml"

# A decision variable naming a table is refused, not followed into a crash.
expect 2 "'run' names a table of the base scenario" -- \
  "$cropline" optimize "$kale" --vary 'run=1,2'

# Options say what they take.
expect 2 "--replications: .*takes a whole number from 1 to 100000, found '0'" -- \
  "$cropline" run "$kale" --replications 0
expect 2 "--seed: .*takes a whole number from 0 to" -- "$cropline" run "$kale" --seed -1
expect 2 "this is a folder" -- "$cropline" validate "$work"
expect 2 "not a regular file" -- "$cropline" validate /dev/zero

# A window in which nothing reaches the sink leaves those KPIs out, and the batch goes on.
cat > "$work/short.toml" <<TOML
[sweep]
name = "short"
replications = 2
[[study]]
base = "$root/scenarios/kale_pipeline.toml"
[[study.parameter]]
path = "run.horizon"
values = ["1 h", "2 s"]
TOML
expect 0 "" -- "$cropline" batch "$work/short.toml" --db "$work/short.db"

# Exported text cannot run as a formula.
sed 's/^name = "three-station buffers"/name = "=cmd|calc"/' "$sweep" > "$work/formula.toml"
"$cropline" batch "$work/formula.toml" --db "$work/f.db" >/dev/null 2>&1
"$cropline" export "$work/f.db" > "$work/f.csv"
if grep -q '^=cmd' "$work/f.csv"; then
  echo "FAIL: a formula went out as it is"
  failed=1
fi
grep -q "^'=cmd" "$work/f.csv" || { echo "FAIL: no inert formula"; failed=1; }
# Written to a file, an export is what it prints.
for format in csv json; do
  "$cropline" export "$work/f.db" --table runs --format $format -o "$work/f.$format.out"
  cmp -s "$work/f.$format.out" <("$cropline" export "$work/f.db" --table runs --format $format) ||
    { echo "FAIL: export -o $format differs from its standard output"; failed=1; }
done

# validate --json of a file of bytes that are no UTF-8 and a terminal escape: JSON that is
# UTF-8 throughout, no raw escape, and the exit status of bad input.
# The file's name holds both too, and the JSON and standard error repeat the name.
bytes="$work/bytes"$'\xff\x1b'"[31m.toml"
printf '[scenario]\nname = "a\xff"\n\x1b[31m = 1\n' > "$bytes"
expect 2 '\\x1b\[31m.toml: [0-9]+ problems?, in the JSON on standard output' -- \
  "$cropline" validate --json "$bytes"
if grep -q $'\x1b' "$work/err"; then
  echo "FAIL: validate --json let a terminal escape through to standard error"
  failed=1
fi
iconv -f UTF-8 -t UTF-8 "$work/out" >/dev/null 2>&1 ||
  { echo "FAIL: validate --json wrote bytes that are no UTF-8"; failed=1; }
if grep -q $'\x1b' "$work/out"; then
  echo "FAIL: validate --json let a terminal escape through"
  failed=1
fi
grep -q '"valid": false' "$work/out" || { echo "FAIL: validate --json said nothing"; failed=1; }

# A scenario in a folder whose name is no UTF-8: its paths (the trials it calibrates from) go
# into --json, which must stay UTF-8 and not fail.
odd="$work/folder"$'\xff'
mkdir -p "$odd"
cp -r "$root/scenarios/examples/kale_own_trials.toml" "$root/scenarios/examples/trials" "$odd/"
for cmd in run compare; do
  args=("$odd/kale_own_trials.toml")
  [[ $cmd == compare ]] && args+=("$odd/kale_own_trials.toml")
  if ! "$cropline" $cmd "${args[@]}" --replications 2 --jobs 1 --json >"$work/out" 2>"$work/err"; then
    echo "FAIL: $cmd --json in a folder named with a byte that is no UTF-8: $(head -c 300 "$work/err")"
    failed=1
  fi
  iconv -f UTF-8 -t UTF-8 "$work/out" >/dev/null 2>&1 ||
    { echo "FAIL: $cmd --json wrote bytes that are no UTF-8"; failed=1; }
done

# A warm-up study holds every run's intervals: past its limit it is refused before any run.
expect 2 "1000 runs of 100000 intervals are 200000000 values; a warm-up study holds at most" -- \
  timeout 20 "$cropline" warmup "$kale" --replications 1000 --intervals 100000
expect 2 "kale.toml is also an input of this command" -- \
  "$cropline" warmup "$kale" --replications 2 --svg "$kale"
cmp -s "$kale" "$root/scenarios/kale_pipeline.toml" || { echo "FAIL: warmup --svg overwrote the scenario"; failed=1; }
# A family of comparisons is refused before any run: too many alternatives, too many runs to
# hold, or one file that does not load (named, with its place).
many=(); for i in $(seq 26); do many+=("$kale"); done
expect 2 "compare takes 1 to 25 alternatives to A \\(B to Z\\), got 26" -- \
  timeout 20 "$cropline" compare "$kale" "${many[@]}"
expect 2 "compare of 3 lines at 100000 runs each would hold 300000 runs at once" -- \
  timeout 20 "$cropline" compare "$kale" "$kale" "$kale" --replications 100000
expect 2 "sweep.toml:[0-9]+:[0-9]+: error: this file is a sweep" -- \
  timeout 20 "$cropline" compare "$kale" "$kale" "$sweep"
# A selection is refused before any run: too many lines, a zone that is no positive number, or
# a file that does not load; a line without the KPI is named with the run that lacks it.
many=(); for i in $(seq 27); do many+=("$kale"); done
expect 2 "select chooses among 2 to 26 lines \\(A to Z\\), got 27" -- \
  timeout 20 "$cropline" select "${many[@]}" --delta 1
expect 2 "--delta, the smallest difference in 'good_per_h' worth telling apart, must be a positive number" -- \
  timeout 20 "$cropline" select "$kale" "$kale" --delta inf
expect 2 "sweep.toml:[0-9]+:[0-9]+: error: this file is a sweep" -- \
  timeout 20 "$cropline" select "$kale" "$sweep" --delta 1
expect 2 "B \\('M/M/1, rho 0.9'\\) does not report 'success_rate' in run 0" -- \
  timeout 20 "$cropline" select "$kale" "$root/scenarios/examples/mm1.toml" --kpi success_rate --delta 0.01
expect 2 "--vary makes the lines from one scenario file, without --study" -- \
  timeout 20 "$cropline" select "$kale" "$kale" --delta 1 --vary "component.harvester.grippers=1,2"
expect 2 "--vary 'component.harvester.gripers=1,2': point 'candidates [^']*': unknown key 'gripers'" -- \
  timeout 20 "$cropline" select "$kale" --delta 1 --vary "component.harvester.gripers=1,2"
expect 2 "--study names a study of a sweep: give one sweep file" -- \
  timeout 20 "$cropline" select "$kale" "$kale" --delta 1 --study kale
expect 2 "sweep 'example sweep' has 2 studies \\(.*\\): name the one to select from with --study" -- \
  timeout 20 "$cropline" select "$sweep" --delta 1
if ! "$cropline" select "$odd/kale_own_trials.toml" "$odd/kale_own_trials.toml" --delta 1 \
  --first-stage 2 --jobs 1 --json >"$work/out" 2>"$work/err"; then
  echo "FAIL: select --json in a folder named with a byte that is no UTF-8: $(head -c 300 "$work/err")"
  failed=1
fi
iconv -f UTF-8 -t UTF-8 "$work/out" >/dev/null 2>&1 ||
  { echo "FAIL: select --json wrote bytes that are no UTF-8"; failed=1; }
# validate of several files checks every one: a folder and a missing file are both located,
# and the valid one is still reported.
expect 2 ":1:1: error: this is a folder, not a file" -- "$cropline" validate "$kale" "$work" "$work/none.toml"
grep -q "kale.toml: valid: scenario" "$work/out" || { echo "FAIL: validate of several left out the valid one"; failed=1; }
grep -q "none.toml:1:1: error: cannot open the file" "$work/err" || { echo "FAIL: validate of several left out the missing one: $(head -c 300 "$work/err")"; failed=1; }
# A sweep where a scenario belongs, and the other way round, is told what it is, once.
expect 2 "sweep.toml:[0-9]+:[0-9]+: error: this file is a sweep \\(it has \\[sweep\\]\\), not a scenario" -- \
  "$cropline" warmup "$sweep"
[[ $(wc -l < "$work/err") == 1 ]] || { echo "FAIL: a sweep run as a scenario: $(cat "$work/err")"; failed=1; }
expect 2 "kale.toml:[0-9]+:[0-9]+: error: this file is a scenario \\(it has \\[scenario\\]\\), not a sweep" -- \
  "$cropline" batch "$kale" --db "$work/c.db"
[[ ! -e "$work/c.db" ]] || { echo "FAIL: batch of a scenario made a store"; failed=1; }

((failed == 0)) && echo "PASS"
