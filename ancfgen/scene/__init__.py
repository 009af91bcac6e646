"""Stage 3 -- scene: what to solve, read from TOML or built in Python (``schema``, its keys declared once as
data: ``keys``; the joint kinds one module each: ``joints``), its model, built once (``build``), and its page
docs/scenes.md (``docs``). ``from ancfgen.scene import Scene`` is the entry point; the record types are
re-exported here (a new joint kind need not be: ``ancfgen.scene.joints.<kind>``).
"""

from ancfgen.scene.joints.body_clamp import BodyClamp
from ancfgen.scene.joints.body_drive import BodyDrive
from ancfgen.scene.joints.body_pin import BodyPin
from ancfgen.scene.joints.clamp import Clamp
from ancfgen.scene.joints.pin import Pin
from ancfgen.scene.joints.prescribe import Prescribe
from ancfgen.scene.joints.rheonomic_clamp import RheonomicClamp
from ancfgen.scene.joints.transverse_fibres import TransverseFibres
from ancfgen.scene.keys import SceneError
from ancfgen.scene.schema import (
    Annulus,
    Arc,
    Body,
    Cylinder,
    DynamicAnalysis,
    EdgeLoad,
    EigenAnalysis,
    ElementChoice,
    Fix,
    Force,
    Gravity,
    Helix,
    Initial,
    Line,
    Moment,
    Output,
    PlateSection,
    Pressure,
    Rectangle,
    Scene,
    Sensor,
    Sphere,
    Support,
)

__all__ = ["Annulus", "Arc", "Body", "BodyClamp", "BodyDrive", "BodyPin", "Clamp", "Cylinder", "DynamicAnalysis",
           "EdgeLoad", "EigenAnalysis", "ElementChoice", "Fix", "Force", "Gravity", "Helix", "Initial", "Line", "Moment",
           "Output", "Pin", "PlateSection", "Prescribe", "Pressure", "Rectangle", "RheonomicClamp", "Scene",
           "SceneError", "Sensor", "Sphere", "Support", "TransverseFibres"]
