#!/bin/bash
# A baseline build (e.g. commit 1e3a373 built in a worktree) against this build's CPU defaults at equal spp, two
# seeds each: time, two-seed noise, mean ratio, efficiency gain. Usage: vs_baseline.sh BASELINE_SNELL SCENE...
# (numpy needed for the arithmetic: pip install numpy). CANDIDATE_ARGS adds options to this build's renders.
root="$(cd "$(dirname "$0")/../.." && pwd)"
B="$1"; shift; N="$root/build/release/app/snell"; A="$root/assets"
for sc in "$@"; do
  for seed in 1 2; do
    $B render $A/$sc.glb --backend cpu --spp 16 --size 48x48 --seed $seed --out /tmp/vb_b$seed.pfm --stats /tmp/vb_b$seed.json --quiet
    $N render $A/$sc.glb $CANDIDATE_ARGS --backend cpu --spp 16 --size 48x48 --seed $seed --out /tmp/vb_n$seed.pfm --stats /tmp/vb_n$seed.json --quiet
  done
  python3 - $sc <<'PY'
import json,sys,numpy as np
def pfm(p):
    with open(p,'rb') as f:
        f.readline(); w,h=map(int,f.readline().split()); s=float(f.readline())
        return np.frombuffer(f.read(),dtype='<f4' if s<0 else '>f4').astype(np.float64)
r={}
for k in 'bn':
    a,b=pfm(f'/tmp/vb_{k}1.pfm'),pfm(f'/tmp/vb_{k}2.pfm'); m=(a.mean()+b.mean())/2
    t=sum(json.load(open(f'/tmp/vb_{k}{s}.json'))['time_seconds'] for s in (1,2))/2
    r[k]=(t,np.sqrt(((a-b)**2).mean()/2)/m,m)
(tb,nb,mb),(tn,nn,mn)=r['b'],r['n']
print(f"| {sys.argv[1]} | {tb:.2f} | {100*nb:.1f}% | {tn:.2f} | {100*nn:.1f}% | {mn/mb:.4f} | {(nb/nn)**2*tb/tn:.2f}x |")
PY
done
