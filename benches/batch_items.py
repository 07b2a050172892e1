"""N calls of POST /v1/equilibrium of varied mass as NDJSON on stdout: the batch that
benches/load.sh and benches/ab.sh send (the masses of load.sh's post_eq_vary.lua range,
1500-2400 kg, each once).

    python3 benches/batch_items.py N
"""
import sys

n = int(sys.argv[1])
for i in range(n):
    print('{"id":"%d","url":"/v1/equilibrium","body":{"vehicle":{"id":"dodge-intrepid-1995","mass_kg":%.4f}}}' % (i, 1500 + 900 * i / n))
