"""The scene as MJCF text MotrixSim 0.10.1 accepts, translated mechanically from MuJoCo's `to_xml()`.

Each rule below answers a refusal (or a silent misreading) measured on our scenes; the physics
stays the same (tests/test_motrix.py compares masses, contacts and observations with MuJoCo).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from starter_kit.scene import LEG_BODIES

TERRAIN_BODY = "terrain"
TERRAIN_GEOM = "terrain_{k}"  # names for unnamed world geoms, so contact pairs can name them


def motrix_mjcf(xml: str) -> str:
    """MuJoCo `MjSpec.to_xml()` text → text MotrixSim loads with the same robot and terrain.

    1. `colorspace="auto"` on textures is dropped: MotrixSim knows only sRGB and linear.
    2. Height-field `elevation` lists go on one line: MotrixSim's float-list parser stops at a newline.
    3. The `visual` default class gets `density="0"` back: `to_xml()` drops it (a MuJoCo round-trip
       bug), and re-read, each visual foot sphere would double its foot's mass.
    4. World geoms move into one jointless body, `terrain` (each named): MotrixSim has no "world"
       link to name in a contact sensor or pair (`body2="world"` panics).
    5. MuJoCo's contact sensors go (one-sided ones are refused); a `found` sensor per thigh and calf
       against `terrain` is added back. Foot forces, fall boxes and balls are read from contacts.
    """
    xml = xml.replace(' colorspace="auto"', "")
    xml = re.sub(r'elevation="([^"]*)"', lambda m: 'elevation="' + " ".join(m.group(1).split()) + '"', xml,
                 flags=re.S)
    root = ET.fromstring(xml)
    for default in root.iter("default"):
        if default.get("class") == "visual":
            for geom in default.findall("geom"):
                geom.set("density", "0")
    world = root.find("worldbody")
    terrain = ET.Element("body", name=TERRAIN_BODY)
    for k, geom in enumerate(world.findall("geom")):
        world.remove(geom)
        geom.set("name", geom.get("name") or TERRAIN_GEOM.format(k=k))
        terrain.append(geom)
    world.insert(0, terrain)
    sensors = root.find("sensor")
    if sensors is None:
        sensors = ET.SubElement(root, "sensor")
    for s in sensors.findall("contact"):
        sensors.remove(s)
    for body in LEG_BODIES:
        ET.SubElement(sensors, "contact", name=f"{body}_contact", body1=body, body2=TERRAIN_BODY, data="found")
    return ET.tostring(root, encoding="unicode")
