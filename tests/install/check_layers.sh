#!/usr/bin/env bash
# The layering of the libraries (docs/sim-architecture.md) is enforced by their include paths:
# with only a library's own staged headers and those of the layers below it, an include from
# a layer above must not compile, and one from its own layer must.
# Usage: check_layers.sh STAGE_DIR   (<build>/include, see hvi_add_module)
set -euo pipefail
stage=$1
flags=(-std=c++20 -fsyntax-only -x c++ -isystem /usr/include/eigen3)
compiles() {  # compiles LIBRARIES... -- HEADER
  local dirs=() header
  while [[ $1 != -- ]]; do dirs+=(-I"$stage/$1"); shift; done
  header=$2
  echo "#include \"$header\"" | c++ "${flags[@]}" "${dirs[@]}" - -o /dev/null 2>/dev/null
}
status=0
expect() {  # expect yes|no LIBRARIES... -- HEADER
  local want=$1
  shift
  local got=no
  if compiles "$@"; then got=yes; fi
  local header=${*: -1} args="$*"
  local libs=${args%% --*}
  if [[ $got != "$want" ]]; then
    echo "FAIL: #include \"$header\" seeing [$libs] compiles: $got, expected $want"
    status=1
  else
    echo "ok: #include \"$header\" seeing [$libs] compiles: $got"
  fi
}
sph_deps=(sph sim_models sim_scene par core)
expect yes "${sph_deps[@]}" -- sim/sph/cell_list.hpp
expect no "${sph_deps[@]}" -- sim/tie/coupled.hpp
expect no "${sph_deps[@]}" -- sim/fe/solver.hpp
expect no "${sph_deps[@]}" -- sim/simulate.hpp
expect yes fe sim_scene par core -- sim/fe/grid.hpp
expect no sph sim_models sim_scene core -- sim/sph/solver.hpp
expect no fe sim_scene par core -- sim/sph/solver.hpp
expect yes sim_scene core -- sim/scene_validate.hpp
expect no sim_scene core -- sim/sph/pair_pass.hpp
expect yes core -- core/material.hpp
expect no core -- core/h5.hpp
expect no core -- core/plot.hpp
exit $status
