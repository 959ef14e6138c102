#!/usr/bin/env bash
# Fails when a layer includes a layer above it (docs design.md: core <- {io, render, vision} <- sessions <- app).
set -u
root=${1:-$(git rev-parse --show-toplevel)}
cd "$root" || exit 2
declare -A allowed=(
  [core]="core"
  [io]="core io"
  [render]="core render"
  [vision]="core vision"
  [sessions]="core io render vision sessions"
  [app]="core io render vision sessions app"
)
bad=0
for layer in core io render vision sessions app; do
  [ -d "$layer" ] || continue
  while IFS= read -r hit; do
    file=${hit%%:*}
    inc=$(sed -E 's/.*#include[[:space:]]*[<"]([a-z_]+)\/.*/\1/' <<<"$hit")
    case " ${allowed[$layer]} " in
      *" $inc "*) ;;
      *) if [ -d "$inc" ] && [ "$inc" != "$layer" ]; then
           echo "layering: $hit  ($layer may not include $inc/)"; bad=1
         fi ;;
    esac
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](core|io|render|vision|sessions|app)/' "$layer" --include='*.h' --include='*.cc')
done
if [ $bad -ne 0 ]; then exit 1; fi
echo "layering: ok"
