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
