"""Independent reference values, typed from the seed paper and docs/hand-model.md.

Nothing here is read from the package: these are the numbers the package must
reproduce.
"""

import math

# Seed paper Table 1 (metacarpals) and Table 2 (phalanges), as functions of HL, HB.
TABLES = {
    "thumb": lambda HL, HB: (0.251 * HL, 0.196 * HL, 0.158 * HL),
    "index": lambda HL, HB: (
        math.sqrt((0.374 * HL) ** 2 + (0.126 * HB) ** 2),
        0.265 * HL,
        0.143 * HL,
        0.097 * HL,
    ),
    "middle": lambda HL, HB: (0.373 * HL, 0.277 * HL, 0.170 * HL, 0.108 * HL),
    "ring": lambda HL, HB: (
        math.sqrt((0.336 * HL) ** 2 + (0.077 * HB) ** 2),
        0.259 * HL,
        0.165 * HL,
        0.107 * HL,
    ),
    "little": lambda HL, HB: (
        math.sqrt((0.295 * HL) ** 2 + (0.179 * HB) ** 2),
        0.206 * HL,
        0.117 * HL,
        0.093 * HL,
    ),
}

# Buchholz et al. 1992 proximal phalanges (docs/hand-model.md), fractions of HL.
BUCHHOLZ_PROXIMAL = {"index": 0.245, "middle": 0.266, "ring": 0.244, "little": 0.204}

# docs/hand-model.md: joints per finger in chain order.
JOINTS = {
    "thumb": ["thumb_tm_abd", "thumb_tm_flex", "thumb_mcp_abd", "thumb_mcp_flex", "thumb_ip_flex"],
    "index": ["index_mcp_abd", "index_mcp_flex", "index_pip_flex", "index_dip_flex"],
    "middle": ["middle_mcp_abd", "middle_mcp_flex", "middle_pip_flex", "middle_dip_flex"],
    "ring": ["ring_cmc_abd", "ring_cmc_flex", "ring_mcp_abd", "ring_mcp_flex", "ring_pip_flex", "ring_dip_flex"],
    "little": [
        "little_cmc_abd",
        "little_cmc_flex",
        "little_mcp_abd",
        "little_mcp_flex",
        "little_pip_flex",
        "little_dip_flex",
    ],
}
DOF = {"thumb": 5, "index": 4, "middle": 4, "ring": 6, "little": 6}

# docs/hand-model.md joint limits, degrees.
LIMITS_DEG = {
    "thumb_tm_abd": (-15, 60),
    "thumb_tm_flex": (-25, 35),
    "thumb_mcp_abd": (-10, 10),
    "thumb_mcp_flex": (-10, 60),
    "thumb_ip_flex": (-15, 80),
    "index_mcp_abd": (-20, 20),
    "middle_mcp_abd": (-15, 15),
    "ring_mcp_abd": (-15, 15),
    "little_mcp_abd": (-30, 20),
    "ring_cmc_flex": (0, 15),
    "ring_cmc_abd": (-5, 5),
    "little_cmc_flex": (0, 30),
    "little_cmc_abd": (-10, 10),
}
for _f in ("index", "middle", "ring", "little"):
    LIMITS_DEG[f"{_f}_mcp_flex"] = (-30, 90)
    LIMITS_DEG[f"{_f}_pip_flex"] = (0, 110)
    LIMITS_DEG[f"{_f}_dip_flex"] = (-10, 90)

# docs/hand-model.md palm layout: MCP centres (x in HL, y in HB), right hand.
MCP_CENTRES = {
    "index": (0.447, 0.252),
    "middle": (0.446, 0.0),
    "ring": (0.409, -0.206),
    "little": (0.368, -0.402),
}
BASE_POINTS = {
    "thumb": (0.073, 0.196),
    "index": (0.073, 0.126),
    "middle": (0.073, 0.0),
    "ring": (0.073, -0.129),
    "little": (0.073, -0.223),
}

# (HL, HB) pairs to test at: the default, the ends of the allowed ranges.
HAND_SIZES = [
    (0.19, 0.09),  # typical adult male (default)
    (0.173, 0.079),  # typical adult female
    (0.05, 0.02),  # smallest HL and HB
    (0.05, 0.029),  # smallest HL, ratio 0.58 (largest)
    (0.50, 0.19),  # largest HL, ratio 0.38 (smallest)
    (0.50, 0.25),  # largest HL and HB
]


# Feix, Romero, Schmiedmayer, Dollar, Kragic, "The GRASP Taxonomy of Human Grasp Types",
# IEEE Trans. Human-Machine Systems 46(1):66-77, 2016, Fig. 4: number -> (name, power class,
# opposition type, thumb position), as transcribed in docs/grasp-types.md (its sources listed there).
FEIX = {
    1: ("Large Diameter", "power", "palm", "abducted"),
    2: ("Small Diameter", "power", "palm", "abducted"),
    3: ("Medium Wrap", "power", "palm", "abducted"),
    4: ("Adducted Thumb", "power", "palm", "adducted"),
    5: ("Light Tool", "power", "palm", "adducted"),
    6: ("Prismatic 4 Finger", "precision", "pad", "abducted"),
    7: ("Prismatic 3 Finger", "precision", "pad", "abducted"),
    8: ("Prismatic 2 Finger", "precision", "pad", "abducted"),
    9: ("Palmar Pinch", "precision", "pad", "abducted"),
    10: ("Power Disk", "power", "palm", "abducted"),
    11: ("Power Sphere", "power", "palm", "abducted"),
    12: ("Precision Disk", "precision", "pad", "abducted"),
    13: ("Precision Sphere", "precision", "pad", "abducted"),
    14: ("Tripod", "precision", "pad", "abducted"),
    15: ("Fixed Hook", "power", "palm", "adducted"),
    16: ("Lateral", "intermediate", "side", "adducted"),
    17: ("Index Finger Extension", "power", "palm", "adducted"),
    18: ("Extension Type", "power", "pad", "abducted"),
    19: ("Distal Type", "power", "pad", "abducted"),
    20: ("Writing Tripod", "precision", "side", "abducted"),
    21: ("Tripod Variation", "intermediate", "side", "abducted"),
    22: ("Parallel Extension", "precision", "pad", "adducted"),
    23: ("Adduction Grip", "intermediate", "side", "abducted"),
    24: ("Tip Pinch", "precision", "pad", "abducted"),
    25: ("Lateral Tripod", "intermediate", "side", "adducted"),
    26: ("Sphere 4 Finger", "power", "pad", "abducted"),
    27: ("Quadpod", "precision", "pad", "abducted"),
    28: ("Sphere 3 Finger", "power", "pad", "abducted"),
    29: ("Stick", "intermediate", "side", "adducted"),
    30: ("Palmar", "power", "palm", "adducted"),
    31: ("Ring", "power", "pad", "abducted"),
    32: ("Ventral", "intermediate", "side", "adducted"),
    33: ("Inferior Pincer", "precision", "pad", "abducted"),
}
