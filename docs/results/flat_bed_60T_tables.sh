#!/bin/bash
# The flat-bed 60 T tables of docs/results.md from the committed records (§ Status and § Tests 3 and 4 on
# more beds): one record per bed seed, and every record of the current setup pooled by flow (--labels dir).
#   bash docs/results/flat_bed_60T_tables.sh
set -euo pipefail
cd "$(dirname "$0")/../.."     # the repository root; run with the project installed (README)
R=docs/results; B1=$R/xie1_60T_kn16_calibrated_closure_prog25_flatbed; B2=$R/xie2_60T_kn16_bed6cm_calibrated_closure_prog25_flatbed; B3=$R/xie3_60T_kn16_bed6cm_calibrated_closure_prog25_flatbed; B4=$R/xie4_60T_kn16_bed7cm_calibrated_closure_prog25_flatbed
# a setup's records: its seed-1 directory, then its _seed2 ... _seed5 ones that exist
beds() { echo "$1/metrics.json"; for s in 2 3 4 5; do if [ -f "${1}_seed$s/metrics.json" ]; then echo "${1}_seed$s/metrics.json"; fi; done; }
TESTS_2_TO_4="$(beds $B2) $(beds $B3) $(beds $B4)"
# one record per bed seed (the table of § Status)
ONE="$(beds $B1) $TESTS_2_TO_4"
python -m analysis table --inputs $ONE --out $R/flat_bed_60T_table.csv --fig-dir $R/flat_bed_60T_summary
# every flat-bed 60 T record of the current setup (test 1's 14 of § Which bits decide a test-1 record)
ALL="$(for s in _farwall _seed2 _znver3 _znver3_demnofma _znver3_bednofma _seed3 _seed4 _seed5 _znver3_seed2 _fieldnofma _fieldnofma_seed2 _fieldnofma_seed3 _fieldnofma_seed4 _fieldnofma_seed5; do echo $B1$s/metrics.json; done) $TESTS_2_TO_4"
python -m analysis table --labels dir --inputs $ALL --out $R/flat_bed_60T_all_records_table.csv --fig-dir $R/flat_bed_60T_all_records_summary --figure-formats png
