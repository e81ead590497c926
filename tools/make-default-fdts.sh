#!/usr/bin/env bash
# Regenerates the shipped FDT libraries with quadface's own tools (issue 4, "Default FDTs"):
#   scenes/fdt/        recipe (a): ICT-FaceKit's sculpted shapes combined per each expression's
#                      FACS AUs, fitted region by region on the ICT head (the default library)
#   scenes/fdt-greta/  recipe (b): Greta's AU -> FAP values through the FAP path of the default
#                      MakeHuman head, fitted the same way (the alternative)
# Usage: tools/make-default-fdts.sh [BUILD_DIR]   (needs ../shared/heads for the ICT head)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
qf=$build/quadface
"$qf" import ict -o "$build/heads/ict" --quiet
mkdir -p scenes/fdt scenes/fdt-greta
for e in smile sad fear surprise anger disgust; do
  "$qf" fit --head "$build/heads/ict" --ict "$e" -o "scenes/fdt/$e.json" --quiet
  "$qf" fit --head "$build/heads/makehuman" --greta "$e" -o "scenes/fdt-greta/$e.json" --quiet
done
"$qf" check scenes/fdt || true
