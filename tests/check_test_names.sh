#!/bin/sh
# doctest's --test-case filter splits on ',' and ctest's test list on ';': a TEST_CASE name with
# either would make its ctest entry run nothing and still pass. Fail on such names.
root="$1"
bad=$(grep -rnE 'TEST_CASE\("[^"]*[,;]' "$root/tests")
if [ -n "$bad" ]; then echo "test names with ',' or ';':"; echo "$bad"; exit 1; fi
echo "test names are filter-safe"
