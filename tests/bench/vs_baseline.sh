#!/bin/bash
# A baseline build (e.g. commit 1e3a373 built in a worktree) against this build's CPU defaults at equal spp, two
# seeds each: time, two-seed noise, mean ratio, efficiency gain. Usage: vs_baseline.sh BASELINE_SNELL SCENE...
# (numpy needed for the arithmetic: pip install numpy). CANDIDATE_ARGS adds options to this build's renders;
# SIZE (default 48), SPP (default 16) and BACKEND (default cpu; vulkan compares the two builds' Vulkan renders) set
# the rest.
root="$(cd "$(dirname "$0")/../.." && pwd)"
B="$1"; shift; N="${CANDIDATE:-$root/build/release/app/snell}"; A="$root/assets"
SIZE="${SIZE:-48}"; SPP="${SPP:-16}"; BACKEND="${BACKEND:-cpu}"
T="$(mktemp -d)"; trap 'rm -rf "$T"' EXIT
for sc in "$@"; do
  if [ "$BACKEND" = vulkan ]; then
    # Warm Mesa's shader cache for both builds first: lavapipe compiles a pipeline at its first dispatch (seconds),
    # which would otherwise land in whichever render comes first.
    $B render $A/$sc.glb --backend vulkan --spp 1 --size 8x8 --out $T/w.pfm --quiet
    $N render $A/$sc.glb $CANDIDATE_ARGS --backend vulkan --spp 1 --size 8x8 --out $T/w.pfm --quiet
  fi
  for seed in 1 2; do
    $B render $A/$sc.glb --backend $BACKEND --spp $SPP --size ${SIZE}x$SIZE --seed $seed --out $T/b$seed.pfm --stats $T/b$seed.json --quiet
    $N render $A/$sc.glb $CANDIDATE_ARGS --backend $BACKEND --spp $SPP --size ${SIZE}x$SIZE --seed $seed --out $T/n$seed.pfm --stats $T/n$seed.json --quiet
  done
  python3 - $sc $T <<'PY'
import json,sys,numpy as np
def pfm(p):
    with open(p,'rb') as f:
        f.readline(); w,h=map(int,f.readline().split()); s=float(f.readline())
        return np.frombuffer(f.read(),dtype='<f4' if s<0 else '>f4').astype(np.float64)
r={}
for k in 'bn':
    T=sys.argv[2]; a,b=pfm(f'{T}/{k}1.pfm'),pfm(f'{T}/{k}2.pfm'); m=(a.mean()+b.mean())/2
    t=sum(json.load(open(f'{T}/{k}{s}.json'))['time_seconds'] for s in (1,2))/2
    r[k]=(t,np.sqrt(((a-b)**2).mean()/2)/m,m)
(tb,nb,mb),(tn,nn,mn)=r['b'],r['n']
print(f"| {sys.argv[1]} | {tb:.2f} | {100*nb:.1f}% | {tn:.2f} | {100*nn:.1f}% | {mn/mb:.4f} | {(nb/nn)**2*tb/tn:.2f}x |")
PY
done
