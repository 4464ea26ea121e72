#!/usr/bin/env bash
# The HTML viewer in a real headless Chromium (WebGL through SwiftShader, no GPU): the page of
# the bottle scene and, with $PRIMGRASP_DATA, of the real mug cloud, opened from file:// with
# the network off; the title must name the number of grasps of the plan, and a screenshot must
# not be blank and must show the object's orange near its centre. Exits 77 (CTest's skip)
# with the reason when chromium or ImageMagick is absent.
#   browser_test.sh PRIMGRASP SOURCE_DIR [SCREENSHOT_DIR]
set -euo pipefail
primgrasp=$1
source=$2
keep=${3:-}
command -v chromium >/dev/null || { echo "skipped: chromium is not installed (Debian package chromium)"; exit 77; }
command -v convert >/dev/null || { echo "skipped: ImageMagick's convert is not installed (Debian package imagemagick)"; exit 77; }
work=$(mktemp -d /tmp/primgrasp_browser.XXXXXX)
trap 'rm -rf "$work"' EXIT

browser() {
  # The flags keep Chromium off the network (closed here) and give it WebGL without a GPU.
  # A run is bounded (a hang fails the test, with the reason on stderr: stdout is the page).
  local status=0
  timeout 180 chromium --headless=new --no-sandbox --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --disable-quic --disable-extensions \
    --user-data-dir="$work/profile" --use-angle=swiftshader --enable-unsafe-swiftshader \
    --window-size=1000,700 --virtual-time-budget=30000 "$@" 2>>"$work/chromium.log" || status=$?
  if [ "$status" -ne 0 ]; then
    if [ "$status" -eq 124 ]; then
      echo "FAILED: chromium did not finish within 180 s: $*" >&2
    else
      echo "FAILED: chromium exited with status $status: $*" >&2
    fi
    tail -n 5 "$work/chromium.log" >&2
    exit 1
  fi
}

check_page() {
  local name=$1 input=$2
  shift 2
  "$primgrasp" plan "$input" "$@" --json --html "$work/$name.html" >"$work/$name.json"
  local grasps
  grasps=$(/usr/bin/python3 -c 'import json,sys; print(sum(len(o["grasps"]) for o in json.load(open(sys.argv[1]))["objects"]))' "$work/$name.json")
  browser --dump-dom "file://$work/$name.html" >"$work/$name.dom"
  if ! grep -q "<title>primgrasp: $grasps grasps</title>" "$work/$name.dom"; then
    echo "FAILED: $name: the page's title is not 'primgrasp: $grasps grasps':"
    grep -o "<title>[^<]*</title>" "$work/$name.dom" || true
    tail -n 5 "$work/chromium.log"
    exit 1
  fi
  browser --screenshot="$work/$name.png" "file://$work/$name.html" >/dev/null
  local spread orange
  spread=$(convert "$work/$name.png" -colorspace gray -format "%[fx:standard_deviation]" info:)
  # The middle of the view (the side list is the left 320 px): the share of orange pixels.
  orange=$(convert "$work/$name.png" -crop 340x340+490+180 +repage \
    -fx "(r > 0.5 && r > g + 0.12 && g > b + 0.08) ? 1 : 0" -format "%[fx:mean]" info:)
  echo "$name: title names $grasps grasps; screenshot grey spread $spread, orange share $orange"
  /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 0.05 else 1)" "$spread" ||
    { echo "FAILED: $name: the screenshot is blank"; exit 1; }
  /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 0.01 else 1)" "$orange" ||
    { echo "FAILED: $name: no object colour near the centre"; exit 1; }
  [ -z "$keep" ] || cp "$work/$name.png" "$keep/viewer_$name.png"
}

check_page bottle "$source/examples/scenes/bottle.json" --method both
if [ -n "${PRIMGRASP_DATA:-}" ] && [ -f "$PRIMGRASP_DATA/real/table_scene_mug_stereo_textured.pcd" ]; then
  check_page mug "$PRIMGRASP_DATA/real/table_scene_mug_stereo_textured.pcd"
else
  echo "the real mug cloud is third-party data: PRIMGRASP_DATA is not set, its page is not checked"
fi
echo "passed"
