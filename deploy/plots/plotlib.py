"""Shared helpers for the sigmaplan plot scripts: strict CSV loading, figure
setup, and the world of an episode directory (walls.csv, the occupancy map
that map.txt names)."""

import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (backend must be chosen first)
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402

WALLS_HEADER = ("wall", "closed", "thickness", "x", "y")
WALL_MIN_THICKNESS = 0.05  # [m] thinner walls are drawn this thick
WALL_COLOUR = "0.25"


def die(message):
    """Prints an error naming the script and exits with status 1."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(1)


def read_csv(path, header, text_columns=(), allow_empty=False):
    """Reads a CSV file whose first line must be exactly `header`.

    Returns a dict column -> numpy array: float64 for numeric columns (empty cells
    and 'nan' become NaN), str for the columns named in `text_columns`.
    Exits with a clear message when the file is missing, the header differs,
    a row has the wrong width, a number does not parse, or (unless allow_empty)
    there are no data rows.
    """
    if not os.path.isfile(path):
        die(f"{path}: file not found")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        found = next(reader, None)
        found = [c.strip() for c in found] if found else []
        if found != list(header):
            die(f"{path}: bad header\n  expected: {','.join(header)}\n"
                f"  found:    {','.join(found)}")
        rows, line_nos = [], []
        for line_no, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                die(f"{path}:{line_no}: expected {len(header)} fields, got {len(row)}")
            rows.append(row)
            line_nos.append(line_no)
    if not rows and not allow_empty:
        die(f"{path}: no data rows")

    data = {}
    for i, name in enumerate(header):
        cells = [row[i].strip() for row in rows]
        if name in text_columns:
            data[name] = np.array(cells, dtype=str)
            continue
        values = np.empty(len(cells), dtype=float)
        for j, cell in enumerate(cells):
            try:
                values[j] = float(cell) if cell else np.nan
            except ValueError:
                die(f"{path}:{line_nos[j]}: column '{name}': not a number: {cell!r}")
        data[name] = values
    return data


def read_keys(path, types, optional=(), hint=""):
    """A file of 'key: value' lines -> dict key -> types[key](value).

    Exits with a message naming the file and line for an unknown key or a bad
    value, and for a missing file (`hint` added) or a missing key not in `optional`.
    """
    if not os.path.isfile(path):
        die(f"{path}: file not found{hint}")
    info = {}
    with open(path) as f:
        for line_no, line in enumerate(f, start=1):
            line = line.rstrip("\n")
            if not line.strip():
                continue
            key, sep, value = line.partition(": ")
            if not sep or key not in types:
                die(f"{path}:{line_no}: expected 'key: value' with a key of "
                    f"{', '.join(types)}, got {line!r}")
            try:
                info[key] = types[key](value)
            except ValueError:
                kind = "an integer" if types[key] is int else "a number"
                die(f"{path}:{line_no}: {key}: not {kind}: {value!r}")
    missing = [k for k in types if k not in info and k not in optional]
    if missing:
        die(f"{path}: missing {', '.join(missing)}")
    return info


def read_walls(directory):
    """DIR/walls.csv (sigmaplan-episode writes it when the scenario has walls);
    without it, no walls (empty columns)."""
    path = os.path.join(directory, "walls.csv")
    if not os.path.isfile(path):
        return {name: np.empty(0) for name in WALLS_HEADER}
    return read_csv(path, WALLS_HEADER, allow_empty=True)


def read_map_file(directory):
    """The map_server YAML file that DIR/map.txt names (sigmaplan-episode writes
    it when the scenario has a map); None without map.txt."""
    path = os.path.join(directory, "map.txt")
    if not os.path.isfile(path):
        return None
    return read_keys(path, {"map": str})["map"]


def read_map_yaml(path):
    """The map_server YAML file `path` -> (image [rows top to bottom] of display
    shades in [0, 1], extent (x0, x1, y0, y1)), as services/config/map_file.cc reads it."""
    if not os.path.isfile(path):
        die(f"{path}: map file not found")
    entries = {}
    with open(path) as f:
        for line_no, line in enumerate(f, start=1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            key, sep, value = line.partition(":")
            if not sep:
                die(f"{path}:{line_no}: expected 'key: value', got {line!r}")
            entries[key.strip()] = value.strip().strip("'\"")
    for key in ("image", "resolution", "origin"):
        if key not in entries:
            die(f"{path}: missing '{key}'")
    try:
        resolution = float(entries["resolution"])
        origin = [float(v) for v in entries["origin"].strip("[]").split(",")]
        negate = float(entries.get("negate", 0))
        occupied = float(entries.get("occupied_thresh", 0.65))
        free = float(entries.get("free_thresh", 0.196))
    except ValueError as e:
        die(f"{path}: {e}")
    if len(origin) != 3 or not resolution > 0:
        die(f"{path}: expected origin [x, y, yaw] and a positive resolution")
    image = entries["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(path), image)
    pixels = read_pgm(image)
    p = pixels / 255.0 if negate else (255.0 - pixels) / 255.0
    if entries.get("mode", "trinary") == "scale":
        shade = 1.0 - np.clip((p - free) / (occupied - free), 0.0, 1.0)
    else:
        shade = np.full(p.shape, 0.8)  # unknown
    shade[p > occupied] = 0.0
    shade[p < free] = 1.0
    height, width = pixels.shape
    x0, y0 = origin[0], origin[1]
    return shade, (x0, x0 + width * resolution, y0, y0 + height * resolution)


def read_pgm(path):
    """A P5 (binary) or P2 (text) PGM image -> float array, row 0 at the top,
    values scaled to 0..255."""
    if not os.path.isfile(path):
        die(f"{path}: map image not found")
    with open(path, "rb") as f:
        data = f.read()
    tokens, pos = [], 0
    while len(tokens) < 4:  # magic, width, height, maxval; '#' comments between them
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.find(b"\n", pos)
            pos = len(data) if pos < 0 else pos
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        if start == pos:
            die(f"{path}: truncated PGM header")
        tokens.append(data[start:pos].decode("ascii", "replace"))
    magic = tokens[0]
    if magic not in ("P5", "P2"):
        die(f"{path}: not a PGM image (magic {magic!r}; expected P5 or P2)")
    try:
        width, height, maxval = (int(t) for t in tokens[1:])
    except ValueError:
        die(f"{path}: bad PGM header {tokens[1:]}")
    if width < 1 or height < 1 or not 0 < maxval < 65536:
        die(f"{path}: bad PGM size {width} x {height} or maxval {maxval}")
    count = width * height
    if magic == "P5":
        dtype = np.uint8 if maxval < 256 else np.dtype(">u2")
        body = data[pos + 1:]
        if len(body) < count * np.dtype(dtype).itemsize:
            die(f"{path}: {width} x {height} image truncated")
        values = np.frombuffer(body, dtype=dtype, count=count)
    else:
        try:
            values = np.array(data[pos:].split()[:count], dtype=float)
        except ValueError:
            die(f"{path}: a pixel is not a number")
        if values.size < count:
            die(f"{path}: {width} x {height} image truncated")
    return values.astype(float).reshape(height, width) * (255.0 / maxval)


def wall_patches(walls):
    """Closed walls as filled polygons, open ones as a rectangle per segment."""
    patches = []
    for w in np.unique(walls["wall"]):
        mine = walls["wall"] == w
        points = np.column_stack((walls["x"][mine], walls["y"][mine]))
        if walls["closed"][mine][0]:
            patches.append(Polygon(points, closed=True))
            continue
        half = max(walls["thickness"][mine][0], WALL_MIN_THICKNESS) / 2
        for a, b in zip(points[:-1], points[1:]):
            d = b - a
            length = np.hypot(*d)
            if length == 0:
                continue
            nrm = np.array([-d[1], d[0]]) / length * half
            patches.append(Polygon([a + nrm, b + nrm, b - nrm, a - nrm], closed=True))
    return patches



def draw_map(ax, shade, extent):
    """The map of read_map_yaml in gray, under everything else."""
    ax.imshow(shade, cmap="gray", vmin=0.0, vmax=1.0, extent=extent, origin="upper",
              interpolation="nearest", zorder=0)


def draw_walls(ax, walls):
    """The walls of read_walls, if any, dark gray; returns a legend handle for
    them (None without walls)."""
    if not walls["wall"].size:
        return None
    ax.add_collection(PatchCollection(wall_patches(walls), facecolor=WALL_COLOUR,
                                      edgecolor=WALL_COLOUR, linewidth=0.5, zorder=1))
    return Patch(facecolor=WALL_COLOUR, edgecolor=WALL_COLOUR, label="walls")


def bounding_box(xs, ys, map_extent=None, margin=1.0):
    """[x0, x1, y0, y1] around the finite points of the coordinate arrays `xs`
    and `ys` plus `margin`, within `map_extent` if given (a large map does not
    make the view large)."""
    x, y = np.concatenate(xs), np.concatenate(ys)
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    box = [x.min() - margin, x.max() + margin, y.min() - margin, y.max() + margin]
    if map_extent is not None:
        box = [max(box[0], map_extent[0]), min(box[1], map_extent[1]),
               max(box[2], map_extent[2]), min(box[3], map_extent[3])]
    return box


def zero_line(ax):
    """Dashed y = 0 reference line (contact / constraint boundary)."""
    ax.axhline(0.0, color="black", linestyle="--", linewidth=1.0)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"wrote {path}")
