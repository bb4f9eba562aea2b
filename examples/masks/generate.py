"""Regenerate the example mask files used in docs/masks.md (pure Python, no numpy).

Each file is written the way numpy.savetxt writes it by default: '%.18e' values separated by
spaces, one array row per line (one value per line for a 1D array).
"""


def savetxt(name, rows):
    with open(name, "w") as f:
        for r in rows:
            f.write(" ".join("%.18e" % v for v in r) + "\n")


def squares(p, with_zero):
    return {x * x % p for x in range(0 if with_zero else 1, p)}


def mura(p):
    sq = squares(p, False)

    def chi(x):
        x %= p
        return 0 if x == 0 else (1 if x in sq else -1)

    return [[0 if i == 0 else (1 if j == 0 else int(chi(i) * chi(j) == 1)) for j in range(p)] for i in range(p)]


p = 13
m = mura(p)
savetxt("mura13.txt", m)
# The residue test applied to i - 1 and j - 1, with 0 counted as a square: the off-by-one MURA.
sq0 = squares(p, True)
off = [[0 if i == 0 else (1 if j == 0 else int((i - 1 in sq0) == (j - 1 in sq0))) for j in range(p)] for i in range(p)]
savetxt("offbyone13.txt", off)
# "Balanced" decoder: +1 on open cells, -1 on closed ones, the MURA's cell (0, 0) included.
savetxt("balanced13.txt", [[1.0 if v == 1 else -1.0 for v in r] for r in m])
# np.roll(mura, (4, 7), axis=(0, 1))
savetxt("rolled13.txt", [[m[(i - 4) % p][(j - 7) % p] for j in range(p)] for i in range(p)])
# A 1D mask saved with savetxt: one value per line.
savetxt("paley7.txt", [[v] for v in [1, 1, 1, 0, 1, 0, 0]])
# A HURA of order 43 on a hexagon of radius 5 in axial coordinates, NaN outside.
v, rad = 43, 5
r = next(r for r in range(v) if r * r % v == (r - 1) % v)
sqv = squares(v, False)
d = 2 * rad + 1
hura = []
for i in range(d):
    row = []
    for j in range(d):
        if rad <= i + j < d + rad:
            label = ((i - rad) + r * (j - rad)) % v
            row.append(0.0 if label in sqv else 1.0)
        else:
            row.append(float("nan"))
    hura.append(row)
savetxt("hura43.txt", hura)
# The twin-prime URA of Fenimore and Cannon (r = 7 rows, s = 5 columns: row 0 closed, column 0
# open below it, otherwise open iff the Legendre symbols agree), tiled 2 x 2 as np.tile does.
rr, ss = 7, 5
sr, sss = squares(rr, False), squares(ss, False)


def leg(x, q, sq):
    x %= q
    return 0 if x == 0 else (1 if x in sq else -1)


ura = [[0 if i == 0 else (1 if j == 0 else int(leg(i, rr, sr) * leg(j, ss, sss) == 1)) for j in range(ss)] for i in range(rr)]
savetxt("ura7x5_tiled2x2.txt", [[ura[i % rr][j % ss] for j in range(2 * ss)] for i in range(2 * rr)])
