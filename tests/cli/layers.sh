#!/usr/bin/env bash
# Includes go one way (docs/architecture.md, "Layout"): each folder of src/ may include only the
# folders listed for it. Prints every include against the order; exit 1 when there is one.
#   layers.sh SRC_DIR
set -u
cd "$1" || exit 2
declare -A allowed=(
  [core]=""
  [ops]=""
  [io]="core"
  [cpu_ref]="core ops common"
  [backend]="core ops cpu_ref"
  [host]="core ops backend"
  [recon]="core ops backend cpu_ref"
  [inr]="core ops backend recon optim"
  [optim]="core ops backend"
  [udn]="core ops backend optim"
  [plan]="core ops backend recon inr"
  [pipeline]="core ops backend recon inr plan udn"
  [check]="core ops backend cpu_ref recon inr"
  [sim]="core ops backend cpu_ref recon"
  [quality]="core ops backend recon inr plan pipeline sim"
  [run]="core io ops backend recon inr plan udn pipeline"
)
bad=0
for dir in */; do
  dir=${dir%/}
  if [ -z "${allowed[$dir]+set}" ]; then echo "layers: src/$dir is not in the order (tests/cli/layers.sh)"; bad=1; continue; fi
  while IFS=: read -r file inc; do
    top=${inc%%/*}
    [ "$top" = "$dir" ] && continue
    case " ${allowed[$dir]} " in *" $top "*) ;; *) echo "layers: src/$file includes $inc ($dir may include: ${allowed[$dir]:-nothing})"; bad=1 ;; esac
  done < <(grep -rhoE '^#include "[a-z_]+/[^"]+"' "$dir" --with-filename | sed -E 's/#include "([^"]+)"/\1/')
done
[ $bad = 0 ] && echo "layers: every include follows the order"
exit $bad
