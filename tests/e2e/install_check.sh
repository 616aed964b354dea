#!/usr/bin/env bash
# install_check.sh BIN SCENE BUILD_DIR: `cmake --install` into a fresh prefix puts magfilt,
# magfiltd and magfilt-sim on PATH with the bash completion, and the installed programs run.
BIN=$1
BUILD=$3
source "$(dirname "$0")/e2e_lib.sh"
prefix=$WORK/prefix
cmake --install "$BUILD" --prefix "$prefix" >"$WORK/install.log" 2>&1 || fail "cmake --install"
for p in magfilt magfiltd magfilt-sim; do
  [[ -x $prefix/bin/$p ]] || fail "$p not installed in $prefix/bin"
  "$prefix/bin/$p" --version | grep -q '^[0-9]*\.[0-9]*\.[0-9]' || fail "$p --version"
done
comp=$prefix/share/bash-completion/completions/magfilt
[[ -f $comp ]] || fail "no bash completion at $comp"
[[ -f $prefix/share/magfilt/scenes/quickstart.json ]] || fail "scenes not installed"
# the completion offers the subcommands, and submit's flags, of the installed magfilt
got=$(PATH=$prefix/bin:$PATH bash -c "source $comp; COMP_WORDS=(magfilt su); COMP_CWORD=1; _magfilt; echo \${COMPREPLY[*]}")
[[ $got == submit ]] || fail "completion of 'magfilt su': '$got'"
got=$(PATH=$prefix/bin:$PATH bash -c "source $comp; COMP_WORDS=(magfilt submit --na); COMP_CWORD=2; _magfilt; echo \${COMPREPLY[*]}")
[[ $got == --name ]] || fail "completion of 'magfilt submit --na': '$got'"
echo "install check: programs, completion and scenes in $prefix"
