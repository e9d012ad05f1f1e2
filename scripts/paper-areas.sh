# The paper's two areas (Babiarz & Jaskot, §4, Figs. 3 and 10), rebuilt from what the paper
# says. Sourced by scripts/make-maps.sh; writes maps/paper-area-1.json and paper-area-2.json.
# The basis of every dimension (the paper's sentence, or "ours"):
#
# - Size 200 x 150 m, flight altitude 20 m, building heights: ours. "The dimensions given on
#   the graphs are symbolic and are not actual size of the area"; the paper flies "at a
#   constant height" over "cuboids" and gives no heights. (At Δ = 5 m the area is a 41 x 31
#   grid, at 10 m 21 x 16.)
# - Free share about 80 %: the paper's "needed" counts are 77 % to 84 % of the positions
#   generated in every figure on both areas (area 1: 159/200, 77/100, 59/70, 840/1000,
#   79/100, 815/1000, mean 81 %; area 2: 165/200, 840/1000, mean 83 %), as the free positions
#   of Step 4 are on an area about 80 % free. Area 1 is 81 % free, area 2 82 %.
# - Area 1 (Fig. 3, "the first area", a photograph of a city district with the buildings
#   drawn as rectangles): the blocks of the earlier reconstruction drawn from Fig. 3 (six
#   blocks and a low kiosk, at the same centres and proportions), each scaled about its
#   centre by 0.805 (rounded to 1 m) so that 19 % is covered. The kiosk is 6 m high, under the
#   flight altitude: flown over. Start and goal at opposite corners (ours).
# - Area 2 (Fig. 10): "the aim is to investigate the effect of density of obstacles",
#   "increased obstacles", "narrow corridors ... in Example 2, where he concentrated in the
#   area of flight obstacles": nine blocks (more than area 1's six) in one 3 x 3 cluster in the
#   middle of the flight, split by 8 m corridors. The corridors are centred on x = 80, 110 and
#   y = 60, 90 m, multiples of 10 m, so that the 10 m grid, the only step at which the paper's
#   runs "gave a goal", has points in them (the 5 m and 0.5 m grids too). Blocks 26 or 22 m
#   wide so that 18 % is covered. Nine blocks also fit Fig. 13: L + 9 M = 2000 positions, of
#   which about 1210 are free under our sub-area reading (docs/paper-reading.md), against the
#   paper's 1250. Start and goal on the west and east edges, either side of the cluster (ours).

# block LABEL X Y W H HEIGHT: one obstacle's JSON (south-west corner, size, height; metres).
block() {
  printf '  {\n   "x": %s,\n   "y": %s,\n   "w": %s,\n   "h": %s,\n   "label": "%s",\n   "height": %s\n  }' \
    "$2" "$3" "$4" "$5" "${1//_/ }" "$6"
}

# area FILE NAME SX SY GX GY BLOCK...: a map file (each BLOCK is "LABEL X Y W H HEIGHT").
area() {
  local file=$1 name=$2 sx=$3 sy=$4 gx=$5 gy=$6
  shift 6
  {
    printf '{\n "version": 1,\n "name": "%s",\n "width": 200,\n "height": 150,\n' "$name"
    printf ' "start": [\n  %s,\n  %s\n ],\n "goal": [\n  %s,\n  %s\n ],\n' "$sx" "$sy" "$gx" "$gy"
    printf ' "altitude": 20,\n "obstacles": [\n'
    local first=1 b
    for b in "$@"; do
      [ $first = 1 ] || printf ',\n'
      first=0
      # shellcheck disable=SC2086
      block $b
    done
    printf '\n ]\n}'
  } >"$file"
}

paper_areas() {
  # Area 1: label x y w h height (the earlier blocks scaled by 0.805 about their centres).
  area maps/paper-area-1.json "Paper area 1 (Fig. 3), rebuilt" 8 8 192 142 \
    "block_A 24 25 34 27 28" "block_B 86 14 27 39 35" "block_C 144 31 34 24 24" \
    "block_D 28 88 37 32 30" "block_E 99 82 24 37 40" "block_F 150 92 29 29 26" \
    "kiosk 60 62 14 10 6"
  # Area 2: columns x = [50, 76], [84, 106], [114, 140]; rows y = [30, 56], [64, 86], [94, 120].
  local blocks=() k=0 x w y h
  for row in "30 26" "64 22" "94 26"; do
    read -r y h <<<"$row"
    for col in "50 26" "84 22" "114 26"; do
      read -r x w <<<"$col"
      blocks+=("block_$(printf "\\x$(printf %x $((65 + k)))") $x $y $w $h 30")
      k=$((k + 1))
    done
  done
  area maps/paper-area-2.json "Paper area 2 (Fig. 10), rebuilt" 4 46 196 94 "${blocks[@]}"
}
