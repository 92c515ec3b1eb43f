#!/bin/bash
# The flat-bed 60 T tables of docs/results.md from the committed records (§ Status and § Tests 3 and 4 on
# more beds): one record per bed seed, and every record of the current setup pooled by flow (--labels dir).
#   bash docs/results/flat_bed_60T_tables.sh
set -euo pipefail
cd "$(dirname "$0")/../.."     # the repository root; run with the project installed (README)
R=docs/results; B1=$R/xie1_60T_kn16_calibrated_closure_prog25_flatbed; B2=$R/xie2_60T_kn16_bed6cm_calibrated_closure_prog25_flatbed; B3=$R/xie3_60T_kn16_bed6cm_calibrated_closure_prog25_flatbed; B4=$R/xie4_60T_kn16_bed7cm_calibrated_closure_prog25_flatbed
X3=""; for s in 3 4 5; do [ -f ${B3}_seed$s/metrics.json ] && X3="$X3 ${B3}_seed$s/metrics.json"; done
X4=""; for s in 3 4 5; do [ -f ${B4}_seed$s/metrics.json ] && X4="$X4 ${B4}_seed$s/metrics.json"; done
# one record per bed seed (the table of § Status), now with tests 3 and 4's new beds
ONE="$B1/metrics.json ${B1}_seed{2,3,4,5}/metrics.json"
ONE="$(eval echo $ONE) $(eval echo $B2/metrics.json ${B2}_seed{2,3,4,5}/metrics.json) $B3/metrics.json ${B3}_seed2/metrics.json $X3 $B4/metrics.json ${B4}_seed2/metrics.json $X4"
python -m analysis table --inputs $ONE --out $R/flat_bed_60T_table.csv --fig-dir $R/flat_bed_60T_summary
# every flat-bed 60 T record of the current setup (test 1's 14 of § Which bits decide a test-1 record)
ALL="$(for s in _farwall _seed2 _znver3 _znver3_demnofma _znver3_bednofma _seed3 _seed4 _seed5 _znver3_seed2 _fieldnofma _fieldnofma_seed2 _fieldnofma_seed3 _fieldnofma_seed4 _fieldnofma_seed5; do echo $B1$s/metrics.json; done) $(eval echo $B2/metrics.json ${B2}_seed{2,3,4,5}/metrics.json) $B3/metrics.json ${B3}_seed2/metrics.json $X3 $B4/metrics.json ${B4}_seed2/metrics.json $X4"
python -m analysis table --labels dir --inputs $ALL --out $R/flat_bed_60T_all_records_table.csv --fig-dir $R/flat_bed_60T_all_records_summary --figure-formats png
