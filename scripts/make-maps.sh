#!/usr/bin/env bash
# Rebuilds the shipped maps: the paper's two areas (maps/paper-area-*.json, from what the
# paper says: scripts/paper-areas.sh gives the basis of every dimension), then the maps made
# from real data (maps/atlanta.*, maps/helsinki.json) from ../shared/data (see that folder's
# README.md for sources and terms).
#   scripts/make-maps.sh [DATA_DIR]
#   scripts/make-maps.sh --paper      # the paper's areas only (no data, no build)
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/paper-areas.sh
source scripts/paper-areas.sh
paper_areas
if [ "${1:-}" = "--paper" ]; then
  exit 0
fi
DATA="${1:-../shared/data}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
cargo build --quiet --release
BPPT="$CARGO_TARGET_DIR/release/bppt"

# SpaceNet tile (EPSG:32616, 0.5 m/px, 900 x 900 px) as a 2-98 % stretched PNG, with its
# 43 OSM footprints as obstacles; writes maps/atlanta.png next to the map.
"$BPPT" import "$DATA/satellite-atlanta/sample_geotiff.tif" \
  --labels "$DATA/satellite-atlanta/geotiff_labels.geojson" \
  --name "Atlanta suburb (SpaceNet tile, 0.5 m/px)" \
  --attribution "Imagery: SpaceNet / Maxar, CC BY-SA 4.0; footprints: © OpenStreetMap contributors, ODbL" \
  --altitude 30 --clearance 2 --start 10,30 --goal 440,300 -o maps/atlanta.json

# 446 OSM buildings of central Helsinki, each rasterized at 2 m and merged into rectangles.
"$BPPT" import "$DATA/osm-helsinki/buildings.geojson" --cover cells --cell 2 \
  --name "Central Helsinki (OSM buildings)" \
  --attribution "© OpenStreetMap contributors, ODbL" \
  --altitude 25 --clearance 1 -o maps/helsinki.json
