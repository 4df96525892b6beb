#!/usr/bin/env bash
# A screenshot of one part of an HTML report, as docs/ shows them:
#   scripts/report_screenshot.sh REPORT.html ELEMENT_ID OUT.png [WIDTHxHEIGHT]
# Renders the report in headless chromium (as tests/compare/html_report_test
# does) and, once every plot is drawn, leaves the element alone on the page
# (headless chromium paints only the top of a page, and a #fragment scrolls
# before the plots give the page its height).
set -euo pipefail
report="$1" id="$2" out="$3" size="${4:-1400x900}"
[[ -f "$report" ]] || { echo "report_screenshot: no report at $report" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
python3 - "$report" "$id" "$tmp/page.html" <<'PY'
import json, sys
page = open(sys.argv[1], encoding="utf-8").read()
scroll = ("<script>new MutationObserver(function () { if (document.body.dataset.plotsDrawn) {"
          " var e = document.getElementById(%s); if (e) { document.body.replaceChildren(e);"
          " e.style.margin = '12px'; } } })"
          ".observe(document.body, { attributes: true });</script>\n" % json.dumps(sys.argv[2]))
i = page.rindex("</body>")
open(sys.argv[3], "w", encoding="utf-8").write(page[:i] + scroll + page[i:])
PY
timeout -k 5 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run \
  --user-data-dir="$tmp/profile" --virtual-time-budget=30000 --window-size="${size/x/,}" \
  --screenshot="$(realpath -m "$out")" "file://$tmp/page.html" >/dev/null 2>&1
[[ -s "$out" ]] || { echo "report_screenshot: chromium wrote no $out" >&2; exit 1; }
echo "$out"
