# The grasp types of the Feix taxonomy that fivehand synthesises: one template per type.
# definition: the type in one sentence. Fields: docs/grasp-types.md and fivehand.grasp_types.template. Contacts name a part
# (thumb, index, middle, ring, little, palm) and a rule: "pad" (the digit must touch with its
# distal pad only), "any" (must touch, any segment), "optional" (may touch, any segment),
# "none" (must not touch). Parts not listed must not touch. Widths are fractions of HL.
types:
  large_diameter:
    definition: "The four fingers wrap a thick cylinder with their phalanges against the palm; the abducted thumb closes round its far side."
    feix: 1
    title: Large Diameter
    power: power
    opposition: palm
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: wrap
    objects: {shapes: [long], width: [0.2, 0.5]}
    contacts: {thumb: any, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  small_diameter:
    definition: "The same wrap round a thin rod or handle: the fingers nearly fisted, the palm opposite, the abducted thumb closing over it."
    feix: 2
    title: Small Diameter
    power: power
    opposition: palm
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: wrap
    objects: {shapes: [long], width: [0.05, 0.2]}
    contacts: {thumb: any, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  adducted_thumb:
    definition: "The fingers hold a handle against the palm; the adducted thumb lies along the handle and presses it from the side."
    feix: 4
    title: Adducted Thumb
    power: power
    opposition: palm
    thumb: adducted
    vf2: [index, middle, ring, little]
    vf3: [thumb]
    generator: wrap
    objects: {shapes: [long], width: [0.14, 0.35]}
    contacts: {thumb: any, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  light_tool:
    definition: "A thin tool held by the fingers against the palm, the adducted thumb along its side steadying it."
    feix: 5
    title: Light Tool
    power: power
    opposition: palm
    thumb: adducted
    vf2: [index, middle, ring, little]
    vf3: [thumb]
    generator: wrap
    objects: {shapes: [long], width: [0.04, 0.14]}
    contacts: {thumb: any, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  prismatic_4_finger:
    definition: "The four finger pads side by side press one face of the object against the abducted thumb's pad; the palm does not touch."
    feix: 6
    title: Prismatic 4 Finger
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: pads
    arrangement: row
    objects: {shapes: [long, compact], width: [0.05, 0.45]}
    contacts: {thumb: pad, index: pad, middle: pad, ring: pad, little: pad}
  prismatic_3_finger:
    definition: "As prismatic 4 finger with the index, middle and ring pads in a row against the thumb's pad."
    feix: 7
    title: Prismatic 3 Finger
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle, ring]
    generator: pads
    arrangement: row
    objects: {shapes: [long, compact], width: [0.05, 0.45]}
    contacts: {thumb: pad, index: pad, middle: pad, ring: pad}
  prismatic_2_finger:
    definition: "The index and middle pads side by side press one face against the abducted thumb's pad."
    feix: 8
    title: Prismatic 2 Finger
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle]
    generator: pads
    arrangement: row
    objects: {shapes: [long, compact], width: [0.05, 0.45]}
    contacts: {thumb: pad, index: pad, middle: pad}
  power_disk:
    definition: "The palm on the flat face of a disk, the fingers and the abducted thumb curled over its rim."
    feix: 10
    title: Power Disk
    power: power
    opposition: palm
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: wrap
    objects: {shapes: [disk], width: [0.25, 0.6]}
    contacts: {thumb: any, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  power_sphere:
    definition: "The palm against a ball, the fingers curved round it and the abducted thumb closing the cage."
    feix: 11
    title: Power Sphere
    power: power
    opposition: palm
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: wrap
    objects: {shapes: [compact], width: [0.2, 0.5]}
    contacts: {thumb: any, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  precision_disk:
    definition: "The pads of the thumb and the four fingers spread round the rim of a disk; the palm does not touch."
    feix: 12
    title: Precision Disk
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: pads
    arrangement: circle
    objects: {shapes: [disk], width: [0.15, 0.6]}
    contacts: {thumb: pad, index: pad, middle: pad, ring: pad, little: pad}
  precision_sphere:
    definition: "The pads of the thumb and the four fingers spread round a ball; the palm does not touch."
    feix: 13
    title: Precision Sphere
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle, ring, little]
    generator: pads
    arrangement: circle
    objects: {shapes: [compact], width: [0.12, 0.45]}
    contacts: {thumb: pad, index: pad, middle: pad, ring: pad, little: pad}
  tripod:
    definition: "The thumb, index and middle pads spread round a small object, like a three-jaw chuck."
    feix: 14
    title: Tripod
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle]
    generator: pads
    arrangement: circle
    objects: {shapes: [compact, disk], width: [0.05, 0.35]}
    contacts: {thumb: pad, index: pad, middle: pad}
  lateral:
    definition: "The adducted thumb's pad presses a flat object against the radial side of the curled index finger; the other fingers curl out of the way."
    feix: 16
    title: Lateral
    power: intermediate
    opposition: side
    thumb: adducted
    vf2: [index]
    generator: side
    objects: {shapes: [disk], width: [0.1, 0.5]}
    contacts: {thumb: pad, index: side}
  writing_tripod:
    definition: "A pen rests on the radial side of the middle finger's distal segments and is pinched there between the pads of the abducted thumb and the index."
    feix: 20
    title: Writing Tripod
    power: precision
    opposition: side
    thumb: abducted
    vf2: [middle]
    generator: side
    objects: {shapes: [long], width: [0.03, 0.12]}
    contacts: {thumb: pad, index: pad, middle: side}
  lateral_tripod:
    definition: "The adducted thumb's pad presses a thin object against the radial side of the middle finger, the index pad on top of it."
    feix: 25
    title: Lateral Tripod
    power: intermediate
    opposition: side
    thumb: adducted
    vf2: [middle]
    generator: side
    objects: {shapes: [long], width: [0.03, 0.15]}
    contacts: {thumb: pad, index: pad, middle: side}
  fixed_hook:
    definition: "The four fingers hooked round a handle against the palm; the adducted thumb stays off the object."
    feix: 15
    title: Fixed Hook
    power: power
    opposition: palm
    thumb: adducted
    vf2: [index, middle, ring, little]
    generator: wrap
    closes_thumb: false
    objects: {shapes: [long], width: [0.04, 0.3]}
    contacts: {thumb: none, index: optional, middle: optional, ring: optional, little: optional, palm: any}
    min_fingers: 3
  quadpod:
    definition: "The thumb, index, middle and ring pads spread round a small round object."
    feix: 27
    title: Quadpod
    power: precision
    opposition: pad
    thumb: abducted
    vf2: [index, middle, ring]
    generator: pads
    arrangement: circle
    objects: {shapes: [compact, disk], width: [0.08, 0.4]}
    contacts: {thumb: pad, index: pad, middle: pad, ring: pad}
