#!/usr/bin/env bash
# Every function of lib/, apps/, tests/ and python/ with its length in lines,
# longest first, from universal-ctags' end: field (Debian: universal-ctags).
cd "${1:-.}"
git ls-files 'lib/*.cpp' 'lib/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'python/*.cpp' | \
  xargs ctags --c++-kinds=f --fields=+ne --extras=-q -o - 2>/dev/null | \
  awk -F'\t' '{ line=""; end=""; for (i=4;i<=NF;i++){ if ($i ~ /^line:/) line=substr($i,6); if ($i ~ /^end:/) end=substr($i,5)} if (line!="" && end!="") print end-line+1 "\t" $2 ":" line "\t" $1 }' | sort -rn
