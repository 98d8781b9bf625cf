#!/bin/sh
# Fails if models/ or cfd/ include the continuation engine, or continuation/ includes a model.
root="$1"
bad=$(grep -rnE '#include *[<"](cont/|continuation/)' "$root/models" "$root/cfd" 2>/dev/null)
bad2=$(grep -rnE '#include *[<"](models/|cfd/)' "$root/continuation" 2>/dev/null)
if [ -n "$bad$bad2" ]; then echo "dependency rule broken:"; echo "$bad$bad2"; exit 1; fi
echo "dependency rule holds"
