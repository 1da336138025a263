#!/usr/bin/env bash
# The hostile-input matrix: configs, curves, options and files a user may get wrong, each run through the CLI as a
# user would. Every case asserts the exit code (1: refused, 0: ran with a warning, >= 100: a malformed option)
# and that the message names the culprit (file, key or option) and, where there is one, the valid range. Every
# case is refused before any simulation starts, so the whole matrix takes seconds. Prints the matrix.
#   hostile_inputs_test.sh AEROBPM SOURCE_DIR
set -uo pipefail
aerobpm=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
specimens="$src/configs/specimens"
curves="$src/configs/curves"
failures=0
cases=0

# expect RC PATTERN NAME -- COMMAND...: the command exits with RC and its stderr matches the extended regular
# expression PATTERN (case-insensitive). A refused command must not write a result.
expect() {
  local rc_want=$1 pattern=$2 name=$3 rc=0
  shift 4
  cases=$((cases + 1))
  timeout 120 "$@" > out.txt 2> err.txt || rc=$?
  # A run that succeeds (exit 0) prints its result on stdout: the pattern is looked for there too.
  local where=err.txt
  [ "$rc_want" -eq 0 ] && where="err.txt out.txt"
  # No reader in these pipes stops early: under pipefail a writer cut off by SIGPIPE would fail the case.
  local message
  message=$(grep -hv '\[info\]' $where | grep -iE -e "$pattern" | sed -n 1p)
  [ -n "$message" ] || message=$(head -1 err.txt)
  message=$(echo "$message" | sed 's/^\[[^]]*\] //' | cut -c1-200)
  local verdict=ok
  if [ "$rc" -ne "$rc_want" ]; then verdict="FAILED (exit $rc, wanted $rc_want)"
  elif ! grep -qiE -e "$pattern" $where; then verdict="FAILED (no /$pattern/ in the output)"
  elif [ "$rc_want" -ne 0 ] && grep -qiE "error" out.txt; then verdict="FAILED (an error on stdout, not stderr)"
  elif grep -q $'\033' err.txt out.txt; then verdict="FAILED (ANSI escapes in output that is no terminal)"
  fi
  printf '| %s | %s | %s | %s |\n' "$cases" "$name" "$rc" "${message//|/\\|}"
  if [ "$verdict" != ok ]; then
    failures=$((failures + 1))
    echo "    $verdict: $*"
    sed 's/^/    stderr: /' err.txt | head -5
  fi
}

# config NAME: writes stdin to NAME (relative paths in it are relative to the work folder).
config() { cat > "$1"; }

config spec_ok.toml < "$specimens/cg_300.toml"
specimen_with() {  # specimen_with NAME 'sed expression': a variant of the 300-particle preset
  sed "$2" "$specimens/cg_300.toml" > "$1"
}
compress_with() {  # compress_with NAME [EXTRA TOML...]: a short compression config with extra lines
  local name=$1
  shift
  {
    printf '[specimen]\nconfig = "%s"\nseeds = [1]\n' "$specimens/cg_300.toml"
    printf '%s\n' "$@"
  } > "$name"
}
bend_with() {  # bend_with NAME [EXTRA TOML...]: a bending config of the 2,000-particle beam with extra lines
  local name=$1
  shift
  {
    printf '[specimen]\nconfig = "%s"\nseeds = [1]\n' "$specimens/bending_cg_2k.toml"
    printf '%s\n' "$@"
  } > "$name"
}
calibrate_with() {  # calibrate_with NAME 'sed expression' [EXTRA TOML...]: a variant of a short calibration
  local name=$1 edit=$2
  shift 2
  sed -e "s|\.\./\.\./configs/|$src/configs/|" -e "$edit" "$src/tests/data/calibrate_resume.toml" > "$name"
  printf '%s\n' "$@" >> "$name"
}
predict_with() {  # predict_with NAME [EXTRA TOML...]: a prediction config; its model is model_ok.toml
  local name=$1
  shift
  {
    printf '[specimen]\nconfig = "%s"\nseeds = [1]\n[compression]\npunch_speed_mm_s = 8000.0\n' "$specimens/cg_300.toml"
    printf '%s\n' "$@"
  } > "$name"
}
config model_ok.toml <<EOF
[model]
bond_youngs_modulus_MPa = 30.0
[model.aerogel]
yield_strain = 0.0352
EOF
config no_model.toml <<EOF
[fit]
cost = 1.0
EOF
printf 'strain,stress_MPa,branch\n0.0,0.0,load\n0.1,0.1,load\n0.4,0.3,load\n0.3,0.1,unload\n0.2,0.0,unload\n' > good.csv
sed 's/0.1,0.1,load/0.1,1e308,load/' good.csv > huge.csv
printf 'strain,stress_MPa,branch\n0.0,0.0,load\n0.1,0.0,load\n0.4,0.0,load\n0.3,0.0,unload\n0.2,0.0,unload\n' > zero.csv
sed 's/0.1,0.1,load/0.1,nan,load/' good.csv > nan.csv
sed 's/0.1,0.1,load/0.1,abc,load/' good.csv > text.csv
sed 's/0.4,0.3,load/0.4,0.3,sideways/' good.csv > branch.csv
printf 'strain,stress_MPa,branch\n' > empty.csv
echo "not an HDF5 file" > garbage.h5
touch a_file

echo "| # | case | exit | message |"
echo "|---|---|---|---|"

# --- files and options of every command
expect 105 "does not exist: missing.toml" "config file missing" -- \
  "$aerobpm" generate missing.toml -o s.h5
specimen_with syntax.toml 's/^seed = 1/seed = = 1/'
expect 1 "syntax.toml:5:8: TOML syntax error" "TOML syntax error" -- "$aerobpm" generate syntax.toml -o s.h5
specimen_with unknown.toml 's/^seed = 1/seed = 1\nseeed = 2/'
expect 1 "unknown.toml.*seeed" "misspelt key" -- "$aerobpm" generate unknown.toml -o s.h5
specimen_with near.toml 's/^seed = 1/sead = 1/'
expect 1 "near.toml: sead \(line [0-9]+\): unknown key. Did you mean 'seed'\?" "a misspelt key: the nearest declared one" -- \
  "$aerobpm" generate near.toml -o s.h5
specimen_with negative.toml 's/^diameter_mm = 12.2/diameter_mm = -12.2/'
expect 1 "negative.toml.*diameter_mm.*\[0.01, 10000\]" "length out of range" -- "$aerobpm" generate negative.toml -o s.h5
specimen_with string.toml 's/^length_mm = 27.8/length_mm = "long"/'
expect 1 "string.toml.*length_mm.*number" "number given as text" -- "$aerobpm" generate string.toml -o s.h5
specimen_with fraction.toml 's/^packing_fraction = 0.4525/packing_fraction = 0.9/'
expect 1 "fraction.toml.*packing_fraction.*0\.9" "packing fraction no sphere packing reaches" -- \
  "$aerobpm" generate fraction.toml -o s.h5
specimen_with orientation.toml 's/^orientation = "vertical"/orientation = "sideways"/'
expect 1 "orientation.toml.*orientation.*vertical.*horizontal" "unknown orientation" -- \
  "$aerobpm" generate orientation.toml -o s.h5
specimen_with huge.toml 's/^target_particles = 300/target_particles = 2000000000/'
expect 1 "huge.toml.*target_particles.*GiB of memory" "a specimen too large for memory" -- \
  "$aerobpm" generate huge.toml -o s.h5
specimen_with float_seed.toml 's/^seed = 1/seed = 1.5/'
expect 1 "float_seed.toml.*seed.*integer" "non-integer seed in the config" -- "$aerobpm" generate float_seed.toml -o s.h5
expect 1 "--seed: '-1' is not an integer in the valid range \[0, " "--seed -1" -- "$aerobpm" generate spec_ok.toml --seed -1 -o s.h5
expect 1 "--seed: '99999999999999999999' is not an integer" "--seed with 20 digits" -- "$aerobpm" generate spec_ok.toml --seed 99999999999999999999 -o s.h5
expect 0 "^0\.1\.0 \(with(out)? MPI\)" "compress --version" -- "$aerobpm" compress --version
expect 1 "a_file is a file, not a folder" "output inside a file" -- "$aerobpm" generate spec_ok.toml -o a_file/s.h5
long=$(printf 'x%.0s' $(seq 300))
expect 1 "x\.h5: cannot write the specimen: file name too long" "a 300-character file name" -- "$aerobpm" generate spec_ok.toml -o "$long.h5"

# --- compress
compress_with walls_off.toml '[model.effects]' 'wall_contacts = false'
expect 1 "walls_off.toml.*wall_contacts" "wall contacts switched off" -- "$aerobpm" compress walls_off.toml -o run
compress_with spacing.toml '[compression]' 'max_strain = 0.05' 'strain_spacing = 0.05'
expect 1 "spacing.toml.*strain_spacing.*max_strain" "strain grid as coarse as the test" -- \
  "$aerobpm" compress spacing.toml -o run
compress_with fast.toml '[compression]' 'punch_speed_mm_s = 1e6'
expect 1 "fast.toml.*punch_speed_mm_s.*no sample at all; at most" "a punch so fast the test takes a few steps" -- \
  "$aerobpm" compress fast.toml -o run
compress_with coarse.toml '[compression]' 'max_strain = 0.03' 'punch_speed_mm_s = 20000.0'
expect 0 "coarse.toml.*punch_speed_mm_s.*far from quasi-static; at most" "a fast punch: run, with a warning" -- \
  "$aerobpm" compress coarse.toml -o run_coarse
expect 1 "--speed: at 1e-06 mm/s the test would take about [0-9.e+]+ time steps per specimen, .* days of wall time .*more than \[compression\] max_steps = 1e\+09; give a faster punch, or raise max_steps" \
  "--speed 1e-6: a run of days" -- "$aerobpm" compress coarse.toml --speed 1e-6 -o run
compress_with crawl.toml '[compression]' 'punch_speed_mm_s = 0.0167'
expect 1 "crawl.toml: \[compression\] punch_speed_mm_s \(line 5\): at 0.0167 mm/s the test would take about .*max_steps = 1e\+09" \
  "a punch of 0.0167 mm/s" -- "$aerobpm" compress crawl.toml -o run
compress_with strain.toml '[compression]' 'max_strain = 1.2'
expect 1 "strain.toml.*max_strain.*\[0.0001, 0.95\]" "strain beyond the range" -- "$aerobpm" compress strain.toml -o run
compress_with seeds.toml
sed -i 's/^seeds = \[1\]/seeds = [1, 1]/' seeds.toml
expect 1 "seeds.toml.*seeds.*listed twice" "the same seed twice" -- "$aerobpm" compress seeds.toml -o run
compress_with noseeds.toml
sed -i 's/^seeds = \[1\]/seeds = []/' noseeds.toml
expect 1 "noseeds.toml.*seeds" "no seeds" -- "$aerobpm" compress noseeds.toml -o run
compress_with yield.toml '[model.aerogel]' 'yield_strain = 1.35'
expect 1 "yield.toml.*yield_strain.*\[1e-06, 1\]" "yield strain beyond its declared range" -- \
  "$aerobpm" compress yield.toml -o run
compress_with law.toml '[model]' 'bond_law = "plastic"'
expect 1 "law.toml.*bond_law.*aerogel" "unknown bond law" -- "$aerobpm" compress law.toml -o run
compress_with dt.toml '[solver]' 'time_step_safety = 0.0'
expect 1 "dt.toml.*time_step_safety.*\[0.001, 10\]" "time step safety 0" -- "$aerobpm" compress dt.toml -o run
compress_with table.toml '[compresion]' 'max_strain = 0.1'
expect 1 "table.toml.*compresion" "misspelt table" -- "$aerobpm" compress table.toml -o run
compress_with ok.toml '[compression]' 'max_strain = 0.05'
expect 1 "no_model.toml.*\[model\]" "--model file without [model]" -- "$aerobpm" compress ok.toml --model no_model.toml -o run
expect 1 "--speed: -5 is outside the valid range \[1e-06, 1000000\] of punch_speed_mm_s" "--speed -5" -- "$aerobpm" compress ok.toml --speed -5 -o run
expect 1 "a_file: the output folder is a file" "-o is a file" -- "$aerobpm" compress ok.toml -o a_file
compress_with specimen_missing.toml
sed -i 's|config = ".*"|config = "nowhere.toml"|' specimen_missing.toml
expect 1 "specimen_missing.toml.*config.*nowhere.toml.*does not exist" "specimen config missing" -- "$aerobpm" compress specimen_missing.toml -o run
compress_with garbage_specimen.toml
sed -i 's|config = ".*"|files = ["garbage.h5"]|; /^seeds/d' garbage_specimen.toml
expect 1 "garbage.h5.*HDF5" "specimen file that is not HDF5" -- "$aerobpm" compress garbage_specimen.toml -o run

# --- bend
bend_with bend_crawl.toml '[bending]' 'punch_speed_mm_s = 1e-6'
expect 1 "bend_crawl.toml: \[bending\] punch_speed_mm_s \(line 5\): at 1e-06 mm/s the test would take about [0-9.e+]+ time steps per specimen, .* days of wall time .*more than \[bending\] max_steps = 1e\+09; give a faster punch, or raise max_steps" \
  "bend: a punch of 1e-6 mm/s" -- "$aerobpm" bend bend_crawl.toml -o run
bend_with bend_lab.toml '[bending]' 'punch_speed_mm_s = 0.0167' 'max_steps = 1e8'
expect 1 "bend_lab.toml: \[bending\] punch_speed_mm_s \(line 5\): at 0.0167 mm/s the test would take about .*max_steps = 1e\+08" \
  "bend: a punch of 0.0167 mm/s (1 mm/min) over 4 mm, beyond max_steps = 1e8" -- "$aerobpm" bend bend_lab.toml -o run
bend_with bend_budget.toml '[bending]' 'max_steps = 10'
expect 1 "bend_budget.toml: \[bending\] max_steps \(line 5\): value 10 is outside the valid range \[1000, 1000000000000000\]" "bend: max_steps below its range" -- \
  "$aerobpm" bend bend_budget.toml -o run

# --- calibrate
calibrate_with budget.toml 's/^max_evaluations = .*/max_evaluations = 3/'
expect 1 "budget.toml.*max_evaluations.*at least 5" "budget within the first simplex" -- \
  "$aerobpm" calibrate budget.toml -o "cal$cases"
calibrate_with wide.toml 's/^yield_strain = .*/yield_strain = [0.005, 1.35]/'
expect 1 "wide.toml.*\[calibration.bounds\] yield_strain.*bound 1.35 is outside the declared range \[1e-06, 1\]" "bound beyond the declared range" -- \
  "$aerobpm" calibrate wide.toml -o "cal$cases"
calibrate_with crossed.toml 's/^yield_strain = .*/yield_strain = [0.3, 0.2]/'
expect 1 "crossed.toml.*yield_strain.*lower bound 0.3 is not below the upper bound 0.2" "lower bound above the upper" -- \
  "$aerobpm" calibrate crossed.toml -o "cal$cases"
calibrate_with short.toml 's/^yield_strain = .*/yield_strain = [0.005]/'
expect 1 "short.toml.*yield_strain.*expected \[lower, upper\], found 1 values" "a bound missing" -- "$aerobpm" calibrate short.toml -o "cal$cases"
calibrate_with outside.toml 's/^yield_strain = .*/yield_strain = [0.005, 0.02]/'
expect 1 "outside.toml.*yield_strain.*yield_strain = 0.0352.*outside the bounds \[0.005, 0.02\]" "start outside the bounds" -- \
  "$aerobpm" calibrate outside.toml -o "cal$cases"
calibrate_with positional.toml 's/^\[calibration.bounds\]/lower = [0.005, -3.0, 1.0]\nupper = [0.2, -0.01, 300.0]\n\n[calibration.bounds]/'
expect 1 "positional.toml.*\[calibration\] lower.*named per parameter now; instead of lower / upper write" "bounds in the order of fit" -- \
  "$aerobpm" calibrate positional.toml -o "cal$cases"
calibrate_with unfitted.toml 's/^\[calibration.bounds\]/fit = ["yield_strain"]\n\n[calibration.bounds]/'
expect 1 "unfitted.toml.*softening_ratio.*is not fitted" "a bound of a parameter held" -- "$aerobpm" calibrate unfitted.toml -o "cal$cases"
calibrate_with dupfit.toml 's/^\[calibration.bounds\]/fit = ["yield_strain", "yield_strain"]\n\n[calibration.bounds]/'
expect 1 "dupfit.toml.*fit.*'yield_strain' is named twice" "a parameter fitted twice" -- "$aerobpm" calibrate dupfit.toml -o "cal$cases"
calibrate_with badfit.toml 's/^\[calibration.bounds\]/fit = ["youngs"]\n\n[calibration.bounds]/'
expect 1 "badfit.toml.*fit.*youngs.*yield_strain" "a parameter the law does not have" -- \
  "$aerobpm" calibrate badfit.toml -o "cal$cases"
calibrate_with hugecurve.toml "s|^measured_curve = .*|measured_curve = \"$work/huge.csv\"|"
expect 1 "huge.csv:3: stress_MPa 1e308 is outside \[-10000, 10000\] MPa" "a stress of 1e308" -- "$aerobpm" calibrate hugecurve.toml -o "cal$cases"
calibrate_with zerocurve.toml "s|^measured_curve = .*|measured_curve = \"$work/zero.csv\"|"
expect 1 "zero.csv.*(zero|no area)" "an all-zero curve" -- "$aerobpm" calibrate zerocurve.toml -o "cal$cases"
calibrate_with shortsim.toml 's/^\[compression\]/[compression]\nmax_strain = 0.2/'
expect 1 "shortsim.toml.*max_strain.*0.2.*0.4" "simulated test shorter than the curve" -- \
  "$aerobpm" calibrate shortsim.toml -o "cal$cases"
calibrate_with window.toml 's/^max_evaluations = .*/max_evaluations = 24\nmodulus_window = [0.04, 0.01]/'
expect 1 "window.toml.*modulus_window" "modulus window reversed" -- "$aerobpm" calibrate window.toml -o "cal$cases"
calibrate_with starts.toml 's/^global_points = .*/global_points = 1\nstarts = 3/'
expect 1 "starts.toml.*starts.*3 starts need at least 2 global_points" "more starts than design points" -- \
  "$aerobpm" calibrate starts.toml -o "cal$cases"
calibrate_with unused.toml 's/^global_points = .*/global_points = 5\nstarts = 1/'
expect 1 "unused.toml.*global_points.*would not be used with starts = 1" "a global design no start uses" -- \
  "$aerobpm" calibrate unused.toml -o "cal$cases"
calibrate_with fewposterior.toml 's/^posterior_runs = .*/posterior_runs = 8/'
expect 1 "fewposterior.toml.*posterior_runs.*8 runs cannot fit the posterior's quadratic in 3 parameters: it needs at least 9" \
  "too few posterior runs for its quadratic" -- "$aerobpm" calibrate fewposterior.toml -o "cal$cases"
calibrate_with ok_cal.toml 's/x/x/'
# --- joint calibration: further curves
printf 'displacement_mm,force_N,branch\n0,0,load\n1,2,load\n2,3,load\n' > bend_curve.csv
calibrate_with joint_density.toml 's/x/x/' '[[calibration.curve]]' "measured_curve = \"$src/configs/curves/alginate_1gL.csv\""
expect 1 "joint_density.toml.*\[calibration.curve\[0\]\] measured_curve.*is at 53 kg/m\^3, the measured curve at 66.3 kg/m\^3: give Eq. 1 as \[calibration.power_law\]" \
  "a joint curve at another density without Eq. 1" -- "$aerobpm" calibrate joint_density.toml -o "cal$cases"
calibrate_with joint_kind.toml 's/x/x/' '[[calibration.curve]]' "measured_curve = \"$work/bend_curve.csv\""
expect 1 "joint_kind.toml.*measured_curve.*holds force against displacement \(a bending curve\), but the curve's experiment is compression" \
  "a bending curve named as a compression" -- "$aerobpm" calibrate joint_kind.toml -o "cal$cases"
calibrate_with joint_experiment.toml 's/x/x/' '[[calibration.curve]]' 'experiment = "tension"' \
  "measured_curve = \"$work/bend_curve.csv\""
expect 1 "joint_experiment.toml.*experiment.*'tension' is not an experiment; the experiments: compression, bending" \
  "an unknown experiment" -- "$aerobpm" calibrate joint_experiment.toml -o "cal$cases"
calibrate_with joint_twice.toml 's/x/x/' '[calibration.power_law]' 'b = 3.11' \
  '[[calibration.curve]]' "measured_curve = \"$src/configs/curves/alginate_1gL.csv\"" \
  '[[calibration.curve]]' "measured_curve = \"$src/configs/curves/alginate_1gL.csv\""
expect 1 "joint_twice.toml.*would write the same files as the curve" "the same joint curve twice" -- \
  "$aerobpm" calibrate joint_twice.toml -o "cal$cases"
calibrate_with joint_beam.toml 's/x/x/' '[[calibration.curve]]' 'experiment = "bending"' \
  "measured_curve = \"$work/bend_curve.csv\""
expect 1 "joint_beam.toml.*a bending curve needs its own specimens" "a bending curve without its specimens" -- \
  "$aerobpm" calibrate joint_beam.toml -o "cal$cases"
calibrate_with joint_far.toml 's/x/x/' '[[calibration.curve]]' 'experiment = "bending"' \
  "measured_curve = \"$work/bend_curve.csv\"" '[calibration.curve.bending]' 'max_displacement_mm = 1.0'
expect 1 "joint_far.toml.*max_displacement_mm.*1 mm is below the largest displacement 2 mm" \
  "a bending protocol shorter than its curve" -- "$aerobpm" calibrate joint_far.toml -o "cal$cases"
expect 1 "joint_twice.toml.*\\[calibration\\] curve.*profile computes the cost of the measured curve alone" \
  "profile of a joint calibration" -- "$aerobpm" profile joint_twice.toml -o "prof$cases"
calibrate_with joint_missing.toml 's/x/x/' '[[calibration.curve]]' 'measured_curve = "nowhere.csv"'
expect 1 "joint_missing.toml.*\[calibration.curve\[0\]\] measured_curve.*nowhere.csv' does not exist" "a joint curve file missing" -- \
  "$aerobpm" calibrate joint_missing.toml -o "cal$cases"
calibrate_with foldercurve.toml "s|^measured_curve = .*|measured_curve = \"$work\"|"
expect 1 "$work: is a folder, not a curve file" "a measured curve that is a folder" -- "$aerobpm" calibrate foldercurve.toml -o "cal$cases"
expect 1 "no_model.toml.*\[model\]" "--start file without [model]" -- "$aerobpm" calibrate ok_cal.toml --start no_model.toml -o "cal$cases"
expect 1 "--initial-step: nan is outside the valid range \[1e-06, 10\]" "--initial-step nan" -- \
  "$aerobpm" calibrate ok_cal.toml --initial-step nan -o "cal$cases"
expect 1 "--initial-step: -1 is outside the valid range \[1e-06, 10\]" "--initial-step -1" -- "$aerobpm" calibrate ok_cal.toml --initial-step -1 -o "cal$cases"
mkdir -p edited
printf 'not,a,log\n1,2,3\n' > edited/log.csv
expect 1 "edited/log.csv: this log belongs to a different calibration" "an output folder holding a foreign log.csv" -- "$aerobpm" calibrate ok_cal.toml -o edited

# --- predict
predict_with dens.toml '[prediction]' 'reference_density_kg_m3 = 66.3' '[[prediction.target]]' 'name = "dense"' \
  'density_kg_m3 = 1e6'
expect 1 "dens.toml.*density_kg_m3.*outside the valid range \[0.1, 2000\]" "a target density of 1e6 kg/m^3" -- \
  "$aerobpm" predict dens.toml --model model_ok.toml -o pred
predict_with refzero.toml '[prediction]' 'reference_density_kg_m3 = 0' '[[prediction.target]]' 'name = "a"' \
  'density_kg_m3 = 50'
expect 1 "refzero.toml.*reference_density_kg_m3.*outside the valid range \[0.1, 2000\]" "reference density 0" -- \
  "$aerobpm" predict refzero.toml --model model_ok.toml -o pred
predict_with twins.toml '[prediction]' 'reference_density_kg_m3 = 66.3' '[[prediction.target]]' 'name = "1 g/L"' \
  'density_kg_m3 = 50' '[[prediction.target]]' 'name = "1 g L"' 'density_kg_m3 = 55'
expect 1 "twins.toml.*name.*same files" "two targets writing the same files" -- \
  "$aerobpm" predict twins.toml --model model_ok.toml -o pred
predict_with notarget.toml '[prediction]' 'reference_density_kg_m3 = 66.3'
expect 1 "notarget.toml.*target" "nothing to predict" -- "$aerobpm" predict notarget.toml --model model_ok.toml -o pred
predict_with nomodel.toml '[prediction]' 'reference_density_kg_m3 = 66.3' '[[prediction.target]]' 'name = "a"' \
  'density_kg_m3 = 50'
expect 105 "--model: File does not exist: missing_fit.toml" "calibrated model missing" -- \
  "$aerobpm" predict nomodel.toml --model missing_fit.toml -o pred
predict_with falling.toml '[prediction]' 'reference_density_kg_m3 = 66.3' '[prediction.power_law]' 'b = -3.11' \
  '[[prediction.target]]' 'name = "a"' 'density_kg_m3 = 50'
expect 1 "falling.toml: \[prediction.power_law\] b .*outside the valid range \[0.1, 20\]" \
  "an Eq. 1 exponent that lets the modulus fall with the density" -- \
  "$aerobpm" predict falling.toml --model model_ok.toml -o pred
predict_with bands.toml '[prediction]' 'reference_density_kg_m3 = 66.3' 'band_samples = 2' '[[prediction.target]]' \
  'name = "a"' 'density_kg_m3 = 50'
expect 1 "bands.toml: \[prediction\] band_samples .*posterior.csv' does not exist" \
  "prediction bands of a model without a posterior" -- "$aerobpm" predict bands.toml --model model_ok.toml -o pred
expect 1 "--band-samples 3: .*posterior.csv' does not exist" "--band-samples for a model without a posterior" -- \
  "$aerobpm" predict bands.toml --model model_ok.toml --band-samples 3 -o pred
expect 1 "--band-samples: '2.5' is not an integer in the valid range \[0, 10000\] of band_samples" \
  "--band-samples 2.5" -- "$aerobpm" predict bands.toml --model model_ok.toml --band-samples 2.5 -o pred

# --- study
study_with() {  # study_with NAME [EXTRA TOML...]: a study of the 5 g/L compression with extra lines
  local name=$1
  shift
  {
    printf '[study]\nbase = "%s"\nfull_scale_specimen = "%s"\n' "$src/configs/compression/alginate_5gL_cg1k.toml" \
      "$specimens/full_scale.toml"
    printf '%s\n' "$@"
  } > "$name"
}
study_with safety.toml '[[study.extra]]' 'time_step_safety = 50.0'
expect 1 "safety.toml: \[study.extra\[0\]\] time_step_safety .*outside the valid range \[0.001, 10\]" \
  "a study setting outside the range of the key it stands for" -- "$aerobpm" study safety.toml -o study
study_with speeds.toml 'speeds_mm_s = [8000.0, 0.0]'
expect 1 "speeds.toml: \[study\] speeds_mm_s .*value 0 is outside the valid range \[1e-06, 1000000\]" \
  "a grid value of 0 mm/s" -- "$aerobpm" study speeds.toml -o study

# --- profile and distance
expect 1 "--steps: step -3 moves yield_strain to -0.0704, outside its range" "profile step of -300 %" -- \
  "$aerobpm" profile ok_cal.toml --model model_ok.toml --steps -3 -o prof
expect 1 "nan.csv:3: stress_MPa 'nan' is not finite" "a NaN stress" -- "$aerobpm" distance nan.csv good.csv
expect 1 "text.csv:3: stress_MPa 'abc' is not a number" "text in a number column" -- "$aerobpm" distance text.csv good.csv
expect 1 "branch.csv:4: branch 'sideways'" "unknown branch name" -- "$aerobpm" distance branch.csv good.csv
expect 1 "empty.csv:1: the loading branch" "a curve with a header only" -- "$aerobpm" distance empty.csv good.csv
expect 1 "zero.csv.*(zero|no area)" "distance to an all-zero curve" -- "$aerobpm" distance zero.csv good.csv
printf '\xef\xbb\xbf' | cat - good.csv > bom.csv
expect 0 "relative" "a UTF-8 byte-order mark (skipped)" -- "$aerobpm" distance bom.csv good.csv
expect 109 "unknown command 'simulate'.*generate" "unknown subcommand" -- "$aerobpm" simulate

# --- curve-from-texture (texture-analyser exports of replicate samples)
texture="$src/tests/data/texture"
printf 'Force (N),Distance (mm)\n0,0\n1,1\n2,2\n1,1\n0,0\n' > tex_a.csv
printf 'Force (N),Distance (mm)\n0,0\n1,0.5\n1.5,1\n0.5,0.5\n0,0\n' > tex_b.csv
printf 'Force (N),Distance (mm)\n0,0\n1,1\n2,2\n' > tex_load.csv
printf 'Force (N),Distance (mm)\n1,1\n' > tex_one.csv
printf 'Kraft (N);Zeit (s)\n0;0\n1;1\n' > tex_header.csv
printf 'Force (lbs),Distance (mm)\n0,0\n1,1\n0,0\n' > tex_unit.csv
sed 's/^2,2$/abc,2/' tex_a.csv > tex_text.csv
sed 's/^1,1$/1,inf/' tex_a.csv > tex_inf.csv
sed 's/^0,0$/-1,0/' tex_a.csv > tex_neg.csv
cp tex_a.csv tex_copy.csv
expect 105 "File does not exist: tex_missing.csv" "texture export missing" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_missing.csv --diameter 12 --height 10 -o tex.csv
expect 1 "--diameter: 0 is outside the valid range \[1, 200\] of diameter_mm" "sample diameter 0" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_b.csv --diameter 0 --height 10 -o tex.csv
expect 1 "--height: 10000 is outside the valid range \[1, 200\] of height_mm" "sample height in micrometres" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_b.csv --diameter 12 --height 10000 -o tex.csv
expect 1 "tex_header.csv:2: a row of numbers before the header \(line 1, 'Kraft \(N\);Zeit \(s\)', has no travel column\).*travel \(travel, distance" \
  "texture export: no travel column, the accepted names listed" -- \
  "$aerobpm" curve-from-texture tex_header.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_unit.csv:1: column 'Force \(lbs\)': 'lbs' is not a force unit \(accepted: N, kN" "texture export: unknown force unit" -- \
  "$aerobpm" curve-from-texture tex_unit.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_text.csv:4: force 'abc' \(column 'Force \(N\)'\) is not a number" "texture export: text as a force" -- \
  "$aerobpm" curve-from-texture tex_text.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_inf.csv:3: travel 'inf' \(column 'Distance \(mm\)'\) is not finite" "texture export: an infinite travel" -- \
  "$aerobpm" curve-from-texture tex_inf.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_neg.csv:2: force -1 N \(column 'Force \(N\)'\) is below -0.01 times the largest force 2 N" \
  "texture export: a negative force beyond noise" -- "$aerobpm" curve-from-texture tex_neg.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_load.csv:4: the travel \(column 'Distance \(mm\)'\) never turns.*--loading-only" "texture export: no unloading" -- \
  "$aerobpm" curve-from-texture tex_load.csv --diameter 12 --height 10 -o tex.csv
expect 0 "wrote tex_load_only.csv: 1 replicate\(s\), loading to strain 0.2" "texture export: no unloading, --loading-only" -- \
  "$aerobpm" curve-from-texture tex_load.csv --diameter 12 --height 10 --loading-only -o tex_load_only.csv
expect 1 "tex_one.csv:2: 1 data row\(s\) after the header" "texture export: one data row" -- \
  "$aerobpm" curve-from-texture tex_one.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_a.csv is given twice \(replicates 1 and 2\)" "texture export: a replicate given twice" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_a.csv --diameter 12 --height 10 -o tex.csv
expect 1 "tex_copy.csv has the same bytes as tex_a.csv \(replicate 1\)" "texture export: a copy as a second replicate" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_copy.csv --diameter 12 --height 10 -o tex.csv
expect 1 "the output tex_b.csv is replicate 2's export" "texture export: the curve over a replicate" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_b.csv --diameter 12 --height 10 -o tex_b.csv
expect 0 "reach largest strains from 0.1 \(tex_b.csv\) to 0.2 \(tex_a.csv\): the curve ends at 0.1" \
  "texture export: replicates of different reach (a warning)" -- \
  "$aerobpm" curve-from-texture tex_a.csv tex_b.csv --diameter 12 --height 10 -o tex.csv
expect 0 "wrote tex_example.csv: 2 replicate\(s\), loading to strain 0.4" "texture export: the two example replicates" -- \
  "$aerobpm" curve-from-texture "$texture/alginate_replicate_1.csv" "$texture/alginate_replicate_2.csv" --diameter 12 \
  --height 10 -o tex_example.csv
expect 0 "relative" "texture export: its curve read by distance" -- "$aerobpm" distance tex_example.csv "$curves/alginate_1gL.csv"

# --- import and export
printf 'id,x,y,z,radius\n1,0,0,0.005,4e-4\n2,1e-3,0,0.005,4e-4\n' > particles.csv
printf 'id,x,y,z,radius\n1,0,0,0.005,4e-4\n1,1e-3,0,0.005,4e-4\n' > dup_ids.csv
printf 'id1,id2\n1,2\n2,1\n' > dup_bonds.csv
printf 'id1,id2\n1,3\n' > missing.csv
printf 'id1,id2\n1,2\n' > bonds.csv
printf 't\n\n2 atoms\n1 bonds\n\nAtoms # hybrid\n\n1 1 0 0 0.005 1 0.0008 147\n' > hybrid.data
expect 1 "dup_ids.csv:3: particle id 1 is also on line 2" "a duplicate particle id" -- \
  "$aerobpm" import spec_ok.toml --csv dup_ids.csv bonds.csv -o imp.h5
expect 1 "dup_bonds.csv:3: .*duplicates the bond on line 2" "a bond a-b and b-a" -- \
  "$aerobpm" import spec_ok.toml --csv particles.csv dup_bonds.csv -o imp.h5
expect 1 "missing.csv:2: bond to particle id 3" "a bond to a missing particle" -- \
  "$aerobpm" import spec_ok.toml --csv particles.csv missing.csv -o imp.h5
expect 1 "hybrid.data:6: .*--atom-style" "hybrid without its sub-styles" -- "$aerobpm" import spec_ok.toml --lammps hybrid.data -o imp.h5
expect 1 "--overlap-tolerance: 2 is outside the valid range \[0, 0.5\]" "--overlap-tolerance 2" -- \
  "$aerobpm" import spec_ok.toml --csv particles.csv bonds.csv --overlap-tolerance 2 -o imp.h5
expect 1 "nowhere/imp.h5: cannot write the specimen: folder nowhere does not exist" "import into a missing folder" -- \
  "$aerobpm" import spec_ok.toml --csv particles.csv bonds.csv -o nowhere/imp.h5
expect 106 "one source" "import without a source" -- "$aerobpm" import spec_ok.toml -o imp.h5
expect 0 "wrote imp.h5" "import of two bonded particles" -- "$aerobpm" import spec_ok.toml --csv particles.csv bonds.csv -o imp.h5
# Geometry no specimen has: sizes beyond the plausible range (a wrong length unit), bonds that cannot join their
# spheres, a header count that does not match its section.
printf 'id,x,y,z,radius\n1,0,0,5e297,4e296\n2,1e300,0,5e297,4e296\n' > far.csv
expect 1 "far.csv:2: z = 5e297 is 5e\+297 m with --length-unit 1, outside the plausible range \[-10, 10\] m" \
  "coordinates times 1e300" -- "$aerobpm" import spec_ok.toml --csv far.csv bonds.csv -o imp.h5
expect 1 "particles.csv:2: radius = 4e-4 is 4e-10 m with --length-unit 1e-06, outside the plausible range \[1e-08, 1\] m" \
  "a file in metres read as micrometres" -- "$aerobpm" import spec_ok.toml --csv particles.csv bonds.csv --length-unit 1e-6 -o imp.h5
printf 'id1,id2,length0\n1,2,1\n' > l0.csv
expect 1 "l0.csv:2: bond between particles id 1 and id 2: length0 1 m is 1000 times their centre distance 0.001 m; it must be between 0.5 and 2" \
  "a bond length0 times 1000" -- "$aerobpm" import spec_ok.toml --csv particles.csv l0.csv -o imp.h5
printf 'id,x,y,z,radius\n1,0,0,0.005,5e-4\n2,5e-3,0,0.005,5e-4\n' > apart.csv
expect 1 "bonds.csv:2: bond between particles id 1 and id 2: their centres are 0.005 m apart, 5 times the sum of their radii 0.001 m; a bond joins spheres at most 2 times" \
  "a bond 5 mm long between 1 mm spheres" -- "$aerobpm" import spec_ok.toml --csv apart.csv bonds.csv -o imp.h5
printf 'id1,id2,radius\n1,2,0.4\n' > wide.csv
expect 1 "wide.csv:2: bond between particles id 1 and id 2: radius 0.4 m is larger than the smaller particle radius 0.0004 m" \
  "a bond radius times 1000" -- "$aerobpm" import spec_ok.toml --csv particles.csv wide.csv -o imp.h5
lammps_three() {  # lammps_three ATOMS: three atoms (ids 1, 5, 51; 1 and 51 1 mm apart, 5 20 mm away), bond 1-51
  printf 't\n\n%s atoms\n1 bonds\n1 atom types\n1 bond types\n\n-0.01 0.03 xlo xhi\n-0.01 0.01 ylo yhi\n' "$1"
  printf -- '-0.01 0.02 zlo zhi\n\nAtoms # bpm/sphere\n\n1 1 1 0.0008 147 0 0 0.005\n5 1 1 0.0008 147 0.02 0 0.005\n'
  printf '51 1 1 0.0008 147 0.001 0 0.005\n\nBonds\n\n1 1 1 51\n'
}
lammps_three 3 | head -c -2 > cut.data
expect 1 "cut.data:20: bond between particles id 1 and id 5: their centres are 0.02 m apart, 25 times the sum" \
  "a LAMMPS file cut two bytes short" -- "$aerobpm" import spec_ok.toml --lammps cut.data -o imp.h5
lammps_three 4 > count.data
expect 1 "count.data:18: 'Bonds' begins a section after 3 of the 4 entries of section 'Atoms' \(line 12\) that the header declares on line 3: correct the count '4 atoms'" \
  "a LAMMPS header with a wrong atom count" -- "$aerobpm" import spec_ok.toml --lammps count.data -o imp.h5
printf 'id,x_in,y_in,z_in,radius_in\n1,0,0,0.2,0.016\n' > inches.csv
expect 1 "inches.csv:1: unknown column 'x_in' .*id, x, y, z, radius, any order; a length column may name its unit: x_m, x_mm, x_um" \
  "a column with an unknown unit suffix" -- "$aerobpm" import spec_ok.toml --csv inches.csv bonds.csv -o imp.h5
printf 'id,x\x89\x01,y,z,radius\n' > binary.csv
expect 1 "binary.csv:1: unknown column 'x\\\\x89\\\\x01'" "binary bytes in a header, escaped" -- \
  "$aerobpm" import spec_ok.toml --csv binary.csv bonds.csv -o imp.h5
expect 1 "nowhere/x.data: cannot write the export" "export into a missing folder" -- \
  "$aerobpm" export imp.h5 --lammps nowhere/x.data
expect 1 "particles.csv: .*not an HDF5|particles.csv" "export of a file that is no specimen" -- \
  "$aerobpm" export particles.csv --lammps x.data
expect 114 "--csv: At least 2 required" "export --csv with one file" -- "$aerobpm" export imp.h5 --csv only.csv
expect 1 "--csv \(particles\) and --csv \(bonds\) name the same file same.csv" "export --csv same.csv same.csv" -- \
  "$aerobpm" export imp.h5 --csv same.csv same.csv
expect 1 "the input and --lammps name the same file imp.h5" "an export over its own input" -- "$aerobpm" export imp.h5 --lammps imp.h5
expect 1 "\] -: cannot write the export: '-' would be a file named '-'" "export --lammps -" -- "$aerobpm" export imp.h5 --lammps -
expect 1 "run_coarse/compression.h5 holds the final states of 1 specimen\(s\); give 1 to 1 \(counted from 1" \
  "export --specimen 2 of a one-specimen result" -- "$aerobpm" export run_coarse/compression.h5 --specimen 2 --lammps k.data
expect 1 "--specimen -1: .*give 1 to 1" "export --specimen -1" -- "$aerobpm" export run_coarse/compression.h5 --specimen -1 --lammps k.data
expect 0 "final state of specimen 1 of the compression result" "export --specimen 1: the first, as the log counts" -- \
  "$aerobpm" export run_coarse/compression.h5 --specimen 1 --lammps k.data
expect 0 "wrote R&D <v2>.h5" "import into a file named 'R&D <v2>.h5'" -- \
  "$aerobpm" import spec_ok.toml --csv particles.csv bonds.csv -o "R&D <v2>.h5"
expect 0 "well-formed: R&D <v2>.h5:/" "its XDMF is well-formed XML naming the file" -- \
  python3 -c 'import sys, xml.etree.ElementTree as E; t = E.parse(sys.argv[1]); print("well-formed:", t.find(".//DataItem").text)' "R&D <v2>.xdmf"

echo
echo "$cases cases, $failures failed"
[ "$failures" -eq 0 ]
