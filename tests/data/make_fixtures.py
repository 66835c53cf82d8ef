#!/usr/bin/env python3
"""Writes the small hand-made fixtures in valid/ and invalid/ (one file per defect). Run from this
folder; the outputs are committed, so this script only documents and reproduces them."""
import struct

def w(path, data):
    if isinstance(data, str):
        data = data.encode()
    with open(path, "wb") as f:
        f.write(data)

def ply_header(fmt, count, props, extra=""):
    h = f"ply\nformat {fmt} 1.0\nelement vertex {count}\n"
    h += "".join(f"property {t} {n}\n" for t, n in props)
    return h + extra + "end_header\n"

XYZ = [("float", "x"), ("float", "y"), ("float", "z")]

# ---- valid PLY ----------------------------------------------------------------------------------
w("valid/ply_ascii_crlf.ply", ply_header("ascii", 2, XYZ).replace("\n", "\r\n") + "1 2 3\r\n4 5 6\r\n")
w("valid/ply_ascii_float_colours.ply",
  ply_header("ascii", 2, XYZ + [("float", "red"), ("float", "green"), ("float", "blue")]) +
  "0 0 0 1.0 0.5 0.0\n1 1 1 0.0 0.25 1.0\n")
w("valid/ply_ascii_vertex_list_property.ply",
  ply_header("ascii", 2, [("float", "x"), ("float", "y")], "") .replace("end_header\n", "") +
  "property list uchar int neighbours\nproperty float z\nproperty ushort intensity\nend_header\n" +
  "1 2 3 7 8 9 3 500\n4 5 0 6 65535\n")
# big endian, every scalar type, in an unusual order
types = [("double", "z", ">d"), ("char", "c8", ">b"), ("uchar", "red", ">B"), ("short", "s16", ">h"),
         ("ushort", "u16", ">H"), ("int", "s32", ">i"), ("uint", "u32", ">I"), ("float", "x", ">f"),
         ("float64", "y", ">d"), ("uint8", "green", ">B"), ("int8", "blue", ">b"), ("float32", "nx", ">f")]
rows = [(3.25, -5, 200, -30000, 60000, -2000000000, 4000000000, 1.5, 636896.33, 10, -1, 0.5),
        (-1.0, 127, 0, 32767, 0, 2147483647, 0, -2.5, 636901.70, 255, 127, -1.0)]
body = b"".join(b"".join(struct.pack(t[2], v) for t, v in zip(types, r)) for r in rows)
w("valid/ply_binary_be_all_types.ply",
  (ply_header("binary_big_endian", 2, [(t[0], t[1]) for t in types])).encode() + body)
# faces (with lists) declared before the vertices, then an edge element after them
hdr = ("ply\nformat binary_little_endian 1.0\ncomment faces first\nobj_info made by hand\n"
       "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flag\n"
       "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n")
faces = struct.pack("<B3iB", 3, 0, 1, 2, 9) + struct.pack("<B4iB", 4, 0, 1, 2, 0, 8)
verts = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
w("valid/ply_binary_faces_before_vertices.ply", hdr.encode() + faces + verts + struct.pack("<2i", 0, 1))

# a list inside the vertex element (rows of varying size), little endian, double z far from zero
hdr = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property list uchar ushort neighbours\nproperty double z\nproperty uchar red\nend_header\n")
rows = struct.pack("<2fB2HdB", 1, 2, 2, 7, 8, 5000.25, 10) + struct.pack("<2fBdB", 3, 4, 0, 5001.5, 20) + \
       struct.pack("<2fB3HdB", 5, 6, 3, 1, 2, 3, 5002.75, 30)
w("valid/ply_binary_vertex_list_property.ply", hdr.encode() + rows)

# ---- invalid PLY: one defect each -------------------------------------------------------------------
w("invalid/ply_truncated_binary.ply", ply_header("binary_little_endian", 10, XYZ).encode() + struct.pack("<15f", *range(15)))
w("invalid/ply_truncated_ascii.ply", ply_header("ascii", 4, XYZ) + "1 2 3\n4 5 6\n")
w("invalid/ply_extra_lines_ascii.ply", ply_header("ascii", 1, XYZ) + "1 2 3\n4 5 6\n")
w("invalid/ply_trailing_bytes_binary.ply", ply_header("binary_little_endian", 1, XYZ).encode() + struct.pack("<4f", 1, 2, 3, 4))
w("invalid/ply_count_not_a_number.ply", "ply\nformat ascii 1.0\nelement vertex abc\nproperty float x\nend_header\n")
w("invalid/ply_unknown_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n")
w("invalid/ply_unknown_encoding.ply", "ply\nformat binary_middle_endian 1.0\nelement vertex 0\nend_header\n")
w("invalid/ply_not_ply.ply", "PLY?\nformat ascii 1.0\nend_header\n")
w("invalid/ply_no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n")
w("invalid/ply_non_numeric_ascii.ply", ply_header("ascii", 2, XYZ) + "1 2 3\n4 five 6\n")
w("invalid/ply_too_few_values_ascii.ply", ply_header("ascii", 2, XYZ) + "1 2 3\n4 5\n")
w("invalid/ply_nan_coordinate_ascii.ply", ply_header("ascii", 3, XYZ) + "1 2 3\n4 nan 6\n7 8 9\n")
w("invalid/ply_inf_coordinate_binary.ply", ply_header("binary_little_endian", 2, XYZ).encode() + struct.pack("<6f", 1, 2, 3, float("inf"), 5, 6))
w("invalid/ply_missing_z.ply", ply_header("ascii", 1, XYZ[:2]) + "1 2\n")
w("invalid/ply_absurd_vertex_count.ply", ply_header("binary_little_endian", 99999999999999, XYZ).encode() + struct.pack("<3f", 1, 2, 3))
w("invalid/ply_lying_vertex_count.ply", ply_header("binary_little_endian", 1000000000, XYZ).encode() + struct.pack("<3f", 1, 2, 3))
w("invalid/ply_list_overruns_file.ply",
  ("ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
   "element face 1\nproperty list uchar int vertex_indices\nend_header\n").encode() + struct.pack("<3fB2i", 0, 0, 0, 200, 1, 2))
w("invalid/ply_uchar_out_of_range_ascii.ply", ply_header("ascii", 1, XYZ + [("uchar", "red")]) + "1 2 3 300\n")

# ---- valid PTX --------------------------------------------------------------------------------------
IDENT = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
def ptx(cols, rows, lines, header=IDENT):
    return f"{cols}\n{rows}\n" + header + "".join(l + "\n" for l in lines)
w("valid/ptx_xyz_only.ptx", ptx(2, 2, ["1 0 0", "0 0 0", "0 1 0", "0 0 1"]))
w("valid/ptx_xyz_rgb_no_intensity.ptx", ptx(1, 3, ["1 1 1 10 20 30", "0 0 0 0 0 0", "2 2 2 40 50 60"]))
w("valid/ptx_integer_intensity.ptx", ptx(3, 1, ["1 0 0 -2048", "2 0 0 0", "3 0 0 2047"]))
w("valid/ptx_crlf_short_invalid_lines.ptx",
  ptx(2, 2, ["1 2 3 0.5 1 2 3", "0 0 0", "0 0 0 0.5", "4 5 6 0.25 4 5 6"]).replace("\n", "\r\n"))
# two scans of different sizes, the second rotated 90 degrees about z and shifted, no final newline
rot = "5 6 7\n0 1 0\n-1 0 0\n0 0 1\n0 1 0 0\n-1 0 0 0\n0 0 1 0\n5 6 7 1\n"
two = ptx(1, 2, ["1 0 0 0.1", "0 2 0 0.2"]) + ptx(3, 1, ["1 0 0 0.3", "0 0 0 0.5", "0 0 1 0.4"], rot)
w("valid/ptx_two_scans_two_sizes.ptx", two.rstrip("\n"))

# ---- invalid PTX ------------------------------------------------------------------------------------
w("invalid/ptx_fewer_points_than_grid.ptx", ptx(3, 3, ["1 2 3 0.5"] * 5))
w("invalid/ptx_non_numeric_point.ptx", ptx(1, 2, ["1 2 3 0.5", "1 x 3 0.5"]))
w("invalid/ptx_matrix_row_short.ptx", "1\n1\n" + IDENT.replace("0 0 1 0\n", "0 0 1\n") + "1 2 3 0.5\n")
w("invalid/ptx_nan_point.ptx", ptx(1, 2, ["1 2 3 0.5", "nan 2 3 0.5"]))
w("invalid/ptx_zero_columns.ptx", ptx(0, 5, []))
w("invalid/ptx_inconsistent_values.ptx", ptx(1, 2, ["1 2 3 0.5 1 2 3", "1 2 3 0.5"]))
w("invalid/ptx_columns_not_a_number.ptx", "two\n1\n" + IDENT + "1 2 3 0.5\n")
w("invalid/ptx_header_cut_short.ptx", "4\n4\n0 0 0\n1 0 0\n")
w("invalid/ptx_huge_grid.ptx", ptx(1000000, 1000000, ["1 2 3 0.5"]))
w("invalid/ptx_colour_out_of_range.ptx", ptx(1, 1, ["1 2 3 0.5 300 0 0"]))

# ---- GLF + SLF written from docs/formats.md alone (an independent writer for the reader tests) -------
# They annotate valid/packet_two_scans.pcf (4 points; map 0 has 2 pixels, map 1 has 3 pixels).
def s16(text):
    b = text.encode()
    return struct.pack("<H", len(b)) + b

groups = [  # id, name, rgb, flags, primitive type, 8 params, invalid pixels [(map, pixel)]
    (5, "Plane_0", (10, 20, 30), 0b011, 1, (0, 0, 1, -0.5, 0, 0, 0, 0), [(1, 1)]),
    (8, "ball", (200, 0, 0), 0b110, 2, (1, 2, 3, 0.25, 0, 0, 0, 0), []),
]
glf = b"PCAN_GLF" + struct.pack("<II", 1, 0) + struct.pack("<QI", 4, len(groups))
for gid, name, rgb, flags, ptype, params, pixels in groups:
    glf += struct.pack("<I", gid) + s16(name) + bytes(rgb) + struct.pack("<BB", flags, ptype)
    glf += struct.pack("<8d", *params) + struct.pack("<I", len(pixels))
    glf += b"".join(struct.pack("<HI", m, p) for m, p in pixels)
point_groups = [5, 0xFFFFFFFF, 8, 5]
glf += struct.pack("<4I", *point_groups)
w("valid/packet_two_scans.glf", glf)
labels = ["floor"]  # group 5 -> "floor", group 8 unlabelled
slf = b"PCAN_SLF" + struct.pack("<II", 1, 0) + struct.pack("<QI", 4, len(labels)) + b"".join(s16(l) for l in labels)
slf += struct.pack("<I", 2) + struct.pack("<II", 5, 0) + struct.pack("<II", 8, 0xFFFFFFFF)
slf += struct.pack("<4I", 0, 0xFFFFFFFF, 0xFFFFFFFF, 0)
w("valid/packet_two_scans.slf", slf)
