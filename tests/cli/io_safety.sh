#!/usr/bin/env bash
# io_safety.sh CASE APMAP FIXTURES: one case of the input/output safety CLI tests
# (tests/cli/CMakeLists.txt), run in a fresh folder io/CASE. Each case prints what it found on
# stdout ("refused <exit statuses>, intact"); apmap's own messages go to stderr.
set -eu
case_name=$1 APMAP=$2 FIX=$3
rm -rf "io/$case_name"
mkdir -p "io/$case_name"
cd "io/$case_name"

small() { cp "$FIX/locate/small_meas.csv" m.csv; cp "$FIX/locate/small_truth.csv" t.csv; }
statuses=""
# run ARGS...: runs apmap, appends its exit status to $statuses.
run() {
  set +e
  "$APMAP" "$@"
  statuses="$statuses $?"
  set -e
}

case $case_name in
overwrite_locate_output_is_input)
  small
  ln m.csv hard.csv
  ln -s t.csv soft.csv
  run locate m.csv --method centroid -o m.csv 2>/dev/null
  run locate m.csv --method centroid -o ./m.csv 2>/dev/null
  run locate m.csv --method centroid --geojson hard.csv --origin 55.7,13.2 2>/dev/null
  run locate m.csv --method centroid --truth t.csv -o soft.csv 2>/dev/null
  run locate m.csv --method centroid --truth t.csv -o t.csv 2>err
  grep -q 'refusing to overwrite an input' err
  cmp m.csv "$FIX/locate/small_meas.csv"
  cmp t.csv "$FIX/locate/small_truth.csv"
  echo "refused$statuses, intact"
  ;;
overwrite_track_trajectory_over_its_log)
  cp "$FIX/msilc/5dd3bbcc44333f00067aa7fc.txt" trajectory.csv
  run track trajectory.csv -o .
  cmp trajectory.csv "$FIX/msilc/5dd3bbcc44333f00067aa7fc.txt"
  echo "refused$statuses, intact"
  ;;
overwrite_allan_csv_and_plot_script)
  cp "$FIX/imu/nbs14_10.txt" n.txt
  cp n.txt p.csv  # --plot p.png writes the plotted curves to p.csv
  run allan n.txt --rate 1 --taus 1 --csv ./n.txt 2>/dev/null
  run allan p.csv --rate 1 --taus 1 --plot p.png --yaml m.yaml 2>/dev/null
  cmp n.txt "$FIX/imu/nbs14_10.txt"
  cmp p.csv n.txt
  test ! -e m.yaml  # refused before anything was written
  echo "refused$statuses, intact"
  ;;
overwrite_eval_aps_and_fit_pathloss_plots)
  small
  cp t.csv t.csv.gp
  run eval-aps m.csv t.csv --plot t.csv 2>/dev/null
  run fit-pathloss m.csv --truth t.csv --plot t.csv 2>/dev/null
  cmp t.csv "$FIX/locate/small_truth.csv"
  cmp t.csv.gp t.csv
  echo "refused$statuses, intact"
  ;;
overwrite_convert_into_its_data_set)
  mkdir ds
  printf ',ts,x,y,rssi_1\n0,1,2,3,-50\n' > ds/df.csv
  printf 'id,x,y,z\n1,5,2,2\n' > ds/anchors.csv
  cp ds/anchors.csv anchors.orig
  run convert kolakowski-ble ds -o m.csv --truth ds/anchors.csv
  cmp ds/anchors.csv anchors.orig
  test ! -e m.csv
  echo "refused$statuses, intact"
  ;;
overwrite_simulate_imu_over_its_params)
  cp "$FIX/imu/imu.yaml" p.yaml
  run simulate imu --params p.yaml --scenario still --duration 1 -o p.yaml 2>/dev/null
  cmp p.yaml "$FIX/imu/imu.yaml"
  echo "refused$statuses, intact"
  ;;
pipe_allan_equals_file)
  log=$FIX/msilc/5dd3a33227889b0006b76d2d_excerpt.txt  # 570 kB, far more than a buffer
  # The first line names the input; the rest (sample count, every deviation) must agree.
  "$APMAP" allan "$log" --taus 0.1,1 | tail -n +2 > file.out
  "$APMAP" allan <(cat "$log") --taus 0.1,1 | tail -n +2 > pipe.out
  cat "$log" | "$APMAP" allan /dev/stdin --taus 0.1,1 | tail -n +2 > stdin.out
  "$APMAP" allan "$log" --taus 0.1,1 | head -1 | grep -q '2245 gyro samples'
  "$APMAP" allan <(cat "$log") --taus 0.1,1 | head -1 | grep -q '2245 gyro samples'
  test -s file.out
  cmp file.out pipe.out
  cmp file.out stdin.out
  echo same
  ;;
pipe_locate_and_track_equal_file)
  small
  "$APMAP" locate m.csv --method centroid -o file.csv > /dev/null
  "$APMAP" locate <(cat m.csv) --method centroid -o pipe.csv > /dev/null
  cmp file.csv pipe.csv
  walk=$FIX/ipin/ipin_walk.txt
  "$APMAP" track "$walk" -o file.track > /dev/null
  "$APMAP" track <(cat "$walk") -o pipe.track > /dev/null
  cmp file.track/trajectory.csv pipe.track/trajectory.csv
  cmp file.track/measurements.csv pipe.track/measurements.csv
  echo same
  ;;
dev_zero_is_refused_fast)
  for command in "locate /dev/zero" "allan /dev/zero --rate 1" "track /dev/zero -o z"; do
    set +e
    # shellcheck disable=SC2086
    timeout 2 "$APMAP" $command 2> err
    statuses="$statuses $?"
    set -e
    grep -q '^apmap: /dev/zero:1: no line end in the first 1 MiB' err || { cat err >&2; exit 1; }
  done
  echo "refused$statuses"
  ;;
cr_only_refused_crlf_read)
  small
  tr '\n' '\r' < m.csv > mac.csv
  sed 's/$/\r/' m.csv > dos.csv
  run locate mac.csv 2> err
  grep -q '^apmap: mac.csv:1: CR-only (old Mac) line endings are not supported' err
  "$APMAP" locate m.csv --method centroid -o unix.out > /dev/null
  "$APMAP" locate dos.csv --method centroid -o dos.out > /dev/null
  cmp unix.out dos.out
  echo "refused$statuses, crlf same"
  ;;
duplicate_column_is_an_error)
  small
  sed '1s/$/,x_m/; 2,$s/$/,99/' m.csv > dup.csv
  "$APMAP" locate dup.csv
  ;;
duplicate_anchor_id_is_an_error)
  mkdir ds
  printf ',ts,x,y,rssi_1\n0,1,2,3,-50\n' > ds/df.csv
  printf 'id,x,y,z\n1,5,2,2\n1,9,9,2\n' > ds/anchors.csv
  mkdir ds/calibration
  mv ds/df.csv ds/calibration/calibration_df.csv
  "$APMAP" convert kolakowski-ble ds -o m.csv
  ;;
control_bytes_are_escaped)
  # An ESC sequence that would retitle and clear the terminal, as the BSSID of a measurement.
  { head -1 "$FIX/locate/small_meas.csv"; printf '1,\033]0;pwned\007\033[2J,,,-50,0,0,1,,\n'; } > evil.csv
  run locate evil.csv 2> err
  grep -q 'evil.csv:2: bssid: .*x1b]0;pwned' err || { cat -v err >&2; exit 1; }
  if grep -q "$(printf '\033')" err; then echo "raw ESC in: $(cat -v err)"; exit 1; fi
  echo escaped
  ;;
out_of_memory_names_the_input)
  # The smallest address-space limit (ulimit -v, KiB, in 16 MiB steps) under which apmap
  # locates a small file, then 48 MiB more: 2 M rows (96 MB as 48-byte readings) cannot fit,
  # and the message must say what was too big.
  small
  base=""
  for ((kb = 49152; kb <= 1048576; kb += 16384)); do
    if (ulimit -v $kb && "$APMAP" locate m.csv --method centroid >/dev/null 2>&1); then
      base=$kb
      break
    fi
  done
  [ -n "$base" ] || { echo "no address-space limit lets apmap run"; exit 1; }
  { echo "t_s,bssid,ssid,freq_mhz,rssi_dbm,x_m,y_m,e_m,floor,device"
    yes "0,00:11:22:33:44:55,n,2412,-60,1.5,2.5,0,,p" | head -n 2000000; } >big.csv
  set +e
  (ulimit -v $((base + 49152)) && "$APMAP" locate big.csv -o aps.csv 2>err)
  status=$?
  set -e
  rm -f big.csv
  cat err >&2
  echo "exit $status"
  ;;
*)
  echo "unknown case $case_name" >&2
  exit 2
  ;;
esac
