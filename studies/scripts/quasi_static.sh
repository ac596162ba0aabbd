#!/bin/sh
# Explicit vs quasi-static (adr) runs of the quasi-static cases of docs/quasi-static.md: each case file and its
# *_adr.yaml variant at the case's own (coarse) resolution, one run at a time on one thread, with
# critical_stretch (the case files' criterion) and with mnsc.
#   sh studies/scripts/quasi_static.sh [OUT] [RUN ...]   from the repository root; OUT default results/quasi_static
# RUN is CASE_CRITERION_SOLVER (e.g. scb_pmma_b30_mnsc_adr) to repeat only some runs. For each run the script
# writes OUT/cases/RUN.yaml (the case file with only the criterion line changed), OUT/RUN/ (pdfail run) and
# OUT/RUN/path_metrics.json (pdfail path against the case's reference). It ends with one line of metrics per run.
set -eu
OUT=${1:-results/quasi_static}
[ $# -gt 0 ] && shift
ONLY="$*"
export NUMBA_NUM_THREADS=1
mkdir -p "$OUT/cases"

# case, reference in studies/references/
CASES="
scb_pmma_b30 scb_pmma_b30_experiment
dlsp_a00 dlsp_a00_mts
dlsp_a30 dlsp_a30_mts
dlsp_a45 dlsp_a45_mts
dlsp_a62p5 dlsp_a62p5_mts
"

echo "$CASES" | while read -r case ref; do
    [ -n "$case" ] || continue
    for crit in critical_stretch mnsc; do
        for solver in explicit adr; do
            run="${case}_${crit}_$solver"
            if [ -n "$ONLY" ]; then
                case " $ONLY " in *" $run "*) ;; *) continue ;; esac
            fi
            src="studies/cases/$case.yaml"
            [ "$solver" = adr ] && src="studies/cases/${case}_adr.yaml"
            cfg="$OUT/cases/$run.yaml"
            sed "s/^criterion: {name: critical_stretch, params: {}}/criterion: {name: $crit, params: {}}/" "$src" > "$cfg"
            grep -q "^criterion: {name: $crit, params: {}}" "$cfg" || { echo "no criterion line in $src" >&2; exit 1; }
            echo "== $run" >&2
            pdfail run "$cfg" --out "$OUT/$run"
            pdfail path "$OUT/$run" --case "$cfg" --reference "studies/references/$ref.yaml" > /dev/null
        done
    done
done

python - "$OUT" <<'PY'
import json, pathlib, sys
out = pathlib.Path(sys.argv[1])
keys = ["mean_deviation_mm", "hausdorff_mm", "kink_angle_deg", "reference_kink_angle_deg", "kink_angle_error_deg",
        "crack_length_mm", "n_branches", "path_length_ratio"]
print("run", *keys, "wall_s", "steps", "adr_iterations", sep="\t")
for f in sorted(out.glob("*/path_metrics.json")):
    m = json.loads(f.read_text())
    man = json.loads((f.parent / "manifest.json").read_text())
    cell = lambda v: "-" if v is None else f"{v:.4g}" if isinstance(v, float) else str(v)
    print(f.parent.name, *(cell(m.get(k)) for k in keys), cell(man.get("wall_s")), man.get("steps"),
          cell(man.get("adr", {}).get("iterations")), sep="\t")
PY
