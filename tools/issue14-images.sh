#!/usr/bin/env bash
# Regenerates docs/images/issue14-*.png (issue 14, Deliver 9): the six at t = 1 through the FDT
# path beside the FDT -> FAP -> FAP path, front and three-quarter, on both heads; a blink and
# speech frames through the FAP path. Usage: tools/issue14-images.sh BUILD_DIR [OUT_DIR]
# (OUT_DIR defaults to docs/images). Needs a Vulkan device (lavapipe is fine) and oiiotool.
set -euo pipefail
build=${1:?usage: tools/issue14-images.sh BUILD_DIR [OUT_DIR]}
out=${2:-docs/images}
q="$build/quadface"
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
size=256 # pixels per tile; the sheets are written at 3/4 of that
"$q" import ict -o "$work/ict" --cache "$work/ict-cache" --quiet
"$q" import makehuman -o "$work/makehuman" --quiet
for head in makehuman ict; do
    h="$work/$head"
    tiles=()
    for row in fdt-0 fap-0 fdt-35 fap-35; do
        path=${row%-*} yaw=${row#*-}
        for e in smile sad anger fear disgust surprise; do
            tile="$work/$head-$row-$e.png"
            if [ "$path" = fdt ]; then
                "$q" render --expression "$e" --t 1 --yaw "$yaw" --size ${size}x${size} \
                    --head "$h" --fdt "$src/scenes/fdt" -o "$tile" --quiet
            else
                # Apex frame of a 1 s clip at 4 fps (attack and release 0.25 s): frame 3, t = 1.
                "$q" fap "$e" --t 1 --duration 1 --fps 4 --head "$h" --fdt "$src/scenes/fdt" \
                    -o "$work/$e.fap" --quiet
                "$q" play "$work/$e.fap" --frames 3 --yaw "$yaw" --width $size --head "$h" \
                    -o "$work/$head-$row-$e-####.png" --quiet
                mv "$work/$head-$row-$e-0003.png" "$tile"
            fi
            tiles+=("$tile")
        done
    done
    oiiotool "${tiles[@]}" --mosaic 6x4 --resize $((size * 9 / 2))x$((size * 3)) -o "$out/issue14-fap-vs-fdt-$head.png"
    # Blink: xface_blink frames 1, 4, 6, 8 (8: both lids at 1024); speech frames 3, 12, 22, 45, 70.
    "$q" play "$src/tests/data/fap/xface_blink.fap" --frames 1,4,6,8 --width $size --head "$h" \
        -o "$work/$head-blink-####.png" --quiet
    "$q" play "$src/tests/data/fap/speech_25fps.fap" --frames 3,12,22,45,70 --width $size \
        --head "$h" -o "$work/$head-speech-####.png" --quiet
    oiiotool "$work/$head-blink-0001.png" "$work/$head-blink-0004.png" \
        "$work/$head-blink-0006.png" "$work/$head-blink-0008.png" \
        "$work/$head-speech-0003.png" "$work/$head-speech-0012.png" \
        "$work/$head-speech-0022.png" "$work/$head-speech-0045.png" \
        "$work/$head-speech-0070.png" --mosaic 9x1 --resize $((size * 27 / 4))x$((size * 3 / 4)) -o "$out/issue14-fap-blink-speech-$head.png"
done
