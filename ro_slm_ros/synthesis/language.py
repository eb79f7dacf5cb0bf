"""Natural-language realisation of task specs: plain instructions and real-world scenarios (F3).

Every choice comes from the seeded ``random.Random`` passed in, so a seed gives the same text.
Wording varies in verbs, synonyms, units ("m", "meters", "metres"), number words, clause order,
connectors, where the frame is stated, and relative versus absolute headings. Scenario rewrites add
a site, a tone and purposes, never an action, and always state the frame of every movement.
"""
from __future__ import annotations

import random
from dataclasses import replace

from .tasks import (COMPASS, POLYGON_NAMES, STRAIGHT_MOVES, Again, Altitude, Bearing, Land, Move, Offset, Repeat,
                    Retrace, Return, Shape, Square, Step, TakeOff, TaskSpec, Turn, heading_after)

NUMBER_WORDS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six", 7: "seven", 8: "eight",
                9: "nine", 10: "ten", 11: "eleven", 12: "twelve", 30: "thirty", 45: "forty-five",
                60: "sixty", 90: "ninety", 120: "one hundred twenty", 150: "one hundred fifty",
                180: "one hundred eighty"}
HEADING_NAMES = {0.0: "north", 90.0: "east", 180.0: "south", 270.0: "west"}
WORLD_FRAME = ("in the world frame", "in world axis", "in the world coordinate frame", "along the world axes",
               "relative to the world frame", "in world coordinates", "in the global frame", "using world axes")
BODY_FRAME = ("in the drone's body frame", "in the body frame", "in its body frame", "relative to the drone's body",
              "in the drone's own frame", "relative to its current heading", "in body coordinates",
              "relative to its forward-facing direction", "relative to where its nose points")
AXIS_WORDS = {"forward": ("forward", "forwards", "ahead"), "backward": ("backward", "back", "backwards"),
              "right": ("right", "to the right"), "left": ("left", "to the left"),
              "up": ("up", "upward", "upwards"), "down": ("down", "downward")}
TERSE_BODY_WORDS = {"forward": ("forward", "ahead"), "backward": ("back", "backward"),
                    "left": ("left", "strafe left", "slide left"), "right": ("right", "strafe right", "slide right")}
COMPASS_WORDS = {"north": ("north", "northward", "to the north", "due north"),
                 "south": ("south", "southward", "to the south", "due south"),
                 "east": ("east", "eastward", "to the east", "due east"),
                 "west": ("west", "westward", "to the west", "due west")}
GERUNDS = {"fly": "flying", "move": "moving", "go": "going", "travel": "traveling", "head": "heading",
           "proceed": "proceeding", "translate": "translating", "align": "aligning", "climb": "climbing", "ascend": "ascending", "rise": "rising",
           "gain": "gaining", "descend": "descending", "drop": "dropping", "lower": "lowering",
           "sink": "sinking", "turn": "turning", "rotate": "rotating", "yaw": "yawing", "face": "facing",
           "point": "pointing", "orient": "orienting", "make": "making", "do": "doing", "set": "setting",
           "take": "taking", "lift": "lifting", "land": "landing", "touch": "touching", "shift": "shifting",
           "slide": "sliding", "launch": "launching", "spin": "spinning", "reposition": "repositioning"}
QUADRANT_NAMES = {("left", "backward"): ("left-rear", "rear-left", "back-left"),
                  ("left", "forward"): ("left-front", "front-left"),
                  ("right", "forward"): ("right-front", "front-right"),
                  ("right", "backward"): ("right-rear", "rear-right", "back-right")}
SITES = (
    ("a warehouse roof", "the skylights"), ("a highway bridge", "the bridge deck"), ("a solar farm", "the panel rows"),
    ("a wheat field", "the crop rows"), ("an empty parking lot", "the painted bays"),
    ("a construction site", "the scaffolding"), ("a cell tower", "the antenna mounts"),
    ("a wind turbine", "the blade roots"), ("an oil pipeline", "the pipe joints"), ("an apple orchard", "the tree tops"),
    ("a football stadium", "the stands"), ("a shipping container yard", "the container stacks"),
    ("an electrical substation", "the transformers"), ("a greenhouse complex", "the glass roof"),
    ("an office building facade", "the windows"), ("a dam wall", "the spillway"), ("a railway yard", "the tracks"),
    ("a vineyard", "the vine rows"), ("a school rooftop", "the air-conditioning units"),
    ("a harbor pier", "the mooring posts"), ("a quarry", "the rock face"), ("a forest clearing", "the tree line"),
    ("a flooded street", "the water level"), ("a factory yard", "the loading docks"),
)
OPENERS = (
    "The drone is going to inspect {site}.", "We need a quick survey of {site}.",
    "You are flying an inspection over {site}.", "I need the drone to check {site}.", "Mission: survey {site}.",
    "Please carry out a short inspection flight over {site}.", "Our team is inspecting {site} today.",
    "Time for the weekly check of {site}.", "A client asked for aerial photos of {site}.",
    "Let's do a routine patrol of {site}.", "The maintenance crew wants a look at {site}.",
    "You will survey {site} for damage.", "Inspect {site}.", "Conduct a short inspection of {site}.",
    "Perform a survey flight around {site}.", "Carry out a quick check of {site}.",
)
CLOSERS = ("Keep the flight smooth.", "Fly steadily and keep the camera recording.", "Thanks!",
           "Hold steady at the end so the crew can review the footage.", "Take it slow near {thing}.",
           "Keep the camera on during the whole flight.", "")
MOVE_PURPOSES = ("to get a better view of {thing}", "to scan {thing}", "to line up with {thing}",
                 "to check {thing}", "to reach the next section", "to photograph {thing}", "to cover the area",
                 "to increase the distance from {thing}", "to scan along {thing}", "to shift over to the next lane",
                 "to advance to the next inspection point")
HOLD_PHRASES = ("while keeping the same heading", "keeping the same orientation", "without changing the heading",
                "while holding altitude and heading")
LEADING_HOLD_PHRASES = ("keeping altitude and heading unchanged", "keeping the same heading",
                        "holding altitude and heading", "without turning")
DIAGONAL_PURPOSES = ("to reach the {corner} corner of {thing}", "to follow the slanted edge of {thing}",
                     "to image the corner joint of {thing}", "so the camera can see the edge of {thing}")
CLIMB_PURPOSES = ("to reach a safe inspection height", "to clear the obstacles", "to get above {thing}",
                  "to gain a wider view")
TURN_PURPOSES = ("to point the camera at {thing}", "so the camera looks at {thing}", "to line up with {thing}",
                 "to check the heading", "to look straight at {thing}")
COMPOSED_RULE_RELATIONS = {"travel": ("aligned with", "along", "in line with"),
                           "opposite": ("opposite to", "against", "reversed relative to"),
                           "inside": ("perpendicular to", "at a right angle to", "at 90 degrees to")}
COMPOSED_RULE_PURPOSES = {"travel": ("so the camera looks ahead", "so that the camera faces where it is going"),
                          "opposite": ("so the camera faces the area already covered",
                                       "so that the camera looks back along the path"),
                          "inside": ("so the camera faces sideways into the square", "so the camera looks at the inner area",
                                     "so its camera faces the area being examined")}
# Diagonals in the body frame by their bearing clockwise from the nose: (short, long) names.
BODY_DIAGONALS = {45: ("forward-right", "forward and to the right"), 135: ("back-right", "backward and to the right"),
                  225: ("back-left", "backward and to the left"), 315: ("forward-left", "forward and to the left")}
# Heading rules as operators say them of a square they name by its sense ("clockwise from north").
OPERATOR_SQUARE_RULES = {
    "travel": ("nose along every leg", "facing the way you fly", "facing your direction of travel", "nose first",
               "turning to face each leg"),
    "opposite": ("tail first", "tail leading on every leg", "facing backwards along each leg",
                 "flying backwards on every leg"),
    "inside": ("facing the centre", "nose pointing into the square", "facing the middle of the square",
               "looking in at the centre"),
    "none": ("heading held", "without turning", "holding your heading", "keeping the heading fixed")}
SAME_RULE_AGAIN = (" with the same heading behaviour as the first", ", keeping the same orientation rule as before",
                   " in the same manner as the first square", " to examine the same area in the same way")
SQUARE_PURPOSES = ("to cover the whole area", "to scan around {thing}", "to survey the section",
                   "to inspect the perimeter")


WIDE_NUMBER_WORDS = {0.5: "a half", 1.5: "one and a half", 2.5: "two and a half", 3.5: "three and a half",
                     4.5: "four and a half", 13: "thirteen", 14: "fourteen", 15: "fifteen", 16: "sixteen",
                     18: "eighteen", 20: "twenty", 25: "twenty-five"}


def _wide(n: int | float) -> bool:
    """Whether ``n`` is a distance that only ``tasks.WIDE_DISTANCES_M`` draws (a half, or beyond 12 m)."""
    return n in WIDE_NUMBER_WORDS


def capitalise(text: str) -> str:
    return text[:1].upper() + text[1:]


class Realiser:
    """``revision`` 2 mends the wording faults of revision 1 and adds operator forms (each changes
    the texts drawn, so revision 1 keeps the earlier datasets' bytes). Mended: the N-metre form
    keeps a half ("a 2.5-metre move", not "a 2-metre move"), half a metre is offered once in
    digits, and the terse register (``Composer``) no longer says a turn as a bare "right 15", which
    reads like a strafe. Added (``Composer``): headings as three-digit bearings ("bearing 090"),
    fractions of a turn ("an eighth of a turn right"), a count after a group that names it
    ("...; do the pair four times", "three rounds of: ..."), a slope's distance after its angle ("..., 10 m of travel"),
    simultaneous moves in any axis order and with a verb per axis, a leading "before ...", and
    "start by ..., end by ..., and in between ..."."""

    def __init__(self, rng: random.Random, revision: int = 1):
        self.rng = rng
        self.revision = revision

    def pick(self, options):
        return self.rng.choice(options)

    def chance(self, p: float) -> bool:
        return self.rng.random() < p

    # numbers and units -------------------------------------------------------------------
    def number(self, n: int | float) -> str:
        n = int(n)
        return NUMBER_WORDS[n] if n in NUMBER_WORDS and self.chance(0.25) else str(n)

    def length(self, n: int | float) -> str:
        if _wide(n):
            return self._wide_length(n)
        unit = self.pick(("meters", "meters", "metres", "m", "m"))
        if n == 1:
            unit = {"meters": "meter", "metres": "metre"}.get(unit, unit)
        return f"{n} m" if unit == "m" else f"{self.number(n)} {unit}"

    def bare_number(self, n: int | float) -> str:
        """A distance without its unit, in digits or words."""
        return self.pick((f"{n:g}", WIDE_NUMBER_WORDS[n])) if _wide(n) else self.number(n)

    def _wide_length(self, n: float) -> str:
        """A half or a distance beyond 12 m (``tasks.WIDE_DISTANCES_M``): "1.5 m", "one and a half
        metres", "half a metre", "twenty metres"."""
        unit = self.pick(("meters", "metres", "m"))
        if n == 0.5:
            if self.revision >= 2:
                return self.pick(("0.5 m", "half a metre", "half a meter", f"0.5 {unit if unit != 'm' else 'metres'}"))
            return self.pick(("0.5 m", "half a metre", "half a meter", f"0.5 {unit}"))
        if unit == "m" or self.chance(0.5):
            return f"{n:g} {unit}"
        return f"{WIDE_NUMBER_WORDS[n]} {unit}"

    def length_adjective(self, n: int | float) -> str:
        if self.revision >= 2 and n != int(n):
            return self.pick((f"{n:g}-meter", f"{n:g}-metre", f"{n:g} m", f"{n:g}-m"))
        return self.pick((f"{self.number(n)}-meter", f"{self.number(n)}-metre", f"{n} m", f"{n}-m"))

    def degrees(self, n: float) -> str:
        n = int(abs(n))
        return self.pick((f"{self.number(n)} degrees", f"{n} degrees", f"{n}°", f"{n} deg"))

    def frame(self, frame: str) -> str:
        return self.pick(WORLD_FRAME if frame == "world" else BODY_FRAME)

    def direction(self, direction: str, frame: str, compass: bool) -> str:
        if compass and frame == "world" and direction in COMPASS:
            return self.pick(COMPASS_WORDS[COMPASS[direction]])
        return self.pick(AXIS_WORDS[direction])

    # single actions ----------------------------------------------------------------------------
    def move(self, move: Move, force_frame: bool = False, shift: bool = False) -> str:
        frame = self.frame(move.frame) if (move.frame_stated or force_frame) else ""
        if move.angle is not None:
            return self._diagonal(move, frame or self.frame("body"))
        if move.direction in ("up", "down"):
            clause = self._vertical(move)
        else:
            verb = self.pick(("shift", "move", "slide", "reposition")) if shift else \
                self.pick(("fly", "fly", "move", "go", "travel", "head", "proceed", "translate"))
            where = self.direction(move.direction, move.frame, move.compass_words)
            dist = self.length(move.distance)
            template = self.pick(("{v} {d} {w}", "{v} {w} {d}", "{v} {w} for {d}", "{v} {d} {w}"))
            if where.startswith("to the ") and template == "{v} {w} for {d}":
                template = "{v} {d} {w}"
            clause = template.format(v=verb, d=dist, w=where)
        return self.framed(clause, frame)

    def framed(self, clause: str, frame: str) -> str:
        """The frame said after the clause, or (a third of the time) before it."""
        if not frame:
            return clause
        return f"{frame}, {clause}" if self.chance(0.33) else f"{clause} {frame}"

    def _vertical(self, move: Move) -> str:
        dist = self.length(move.distance)
        if move.direction == "up":
            return self.pick((f"climb {dist}", f"ascend {dist}", f"ascend by {dist}", f"rise {dist}",
                              f"fly {dist} up", f"fly up {dist}", f"go up {dist}", f"gain {dist} of altitude",
                              f"move {dist} upward"))
        return self.pick((f"descend {dist}", f"descend by {dist}", f"drop {dist}", f"fly {dist} down",
                          f"fly down {dist}", f"go down {dist}", f"lower the drone by {dist}",
                          f"sink {dist}", f"move {dist} downward"))

    def corner(self, move: Move) -> str:
        """A diagonal's direction named as a corner: "top-left", "lower-front"."""
        corner_words = {"up": ("top", "upper"), "down": ("bottom", "lower")}
        side_words = {"right": "right", "left": "left", "forward": "front", "backward": "back"}
        return f"{self.pick(corner_words[move.vertical])}-{side_words[move.direction]}"

    def _diagonal(self, move: Move, frame: str) -> str:
        vertical = move.vertical
        horizontal = move.direction
        corner = self.corner(move)
        angle = self.degrees(move.angle)
        dist = self.length(move.distance)
        above = self.pick(("above", "upward from")) if vertical == "up" else self.pick(("below", "downward from"))
        plane = f"the {move.plane} plane"
        frame_plane = self.pick((f"within {plane}, {frame}", f"in {plane}, {frame}"))
        if frame.startswith("in the "):
            frame_plane = self.pick((frame_plane, f"in {plane} of {frame[3:]}", f"in {frame[3:]} {move.plane} plane"))
        return self.pick((
            f"fly {dist} toward the {corner} at {angle} from the horizontal, {frame_plane}",
            f"move diagonally {vertical} and {AXIS_WORDS[horizontal][0]} at {angle} {above} the horizontal for {dist}, {frame_plane}",
            f"head {corner} at an angle of {angle} to the horizontal and cover {dist}, {frame_plane}",
            f"fly a {self.length_adjective(move.distance)} diagonal, {angle} {above} horizontal, going {AXIS_WORDS[horizontal][0]} and {vertical}, {frame_plane}",
            f"{frame_plane}, fly {dist} in the {corner} direction at an angle of {angle} from the horizontal axis",
            f"fly in the {corner} direction {frame_plane} at {angle} from the horizontal axis for a distance of {dist}",
            f"{frame_plane}, move in the {corner} direction, keeping a {int(move.angle)}-degree angle to the horizontal, for {dist}",
            f"fly {dist} along a line {angle} {above} the horizontal, heading toward the {corner}, {frame_plane}",
            f"{frame_plane}, cover {dist} toward the {corner}, tilted {angle} {above} the horizontal",
        ))

    def turn(self, turn: Turn, framed: bool = False) -> str:
        clause = self._turn(turn)
        if not framed or not self.chance(0.4):
            return clause
        frame = self.frame("world" if turn.to is not None or self.chance(0.5) else "body")
        return f"{frame}, {clause}"

    def _turn(self, turn: Turn) -> str:
        if turn.to is not None:
            if turn.as_heading_number:
                angle = self.degrees(turn.to) if turn.to else "0 degrees"
                return self.pick((f"turn to a heading of {angle}", f"set the heading to {angle}",
                                  f"yaw to heading {angle}"))
            name = HEADING_NAMES[turn.to]
            local = self.pick(("", "", "the local ", "the "))
            return self.pick((f"turn to face {local}{name}", f"face {local}{name}", f"yaw to face {local}{name}",
                              f"point the nose {name}", f"rotate until the drone faces {local}{name}",
                              f"orient the drone toward the {name}", f"turn toward the {name}",
                              f"yaw the drone until its nose points toward {local}{name}",
                              f"rotate so that the nose points {name}", f"align the drone to face {local}{name}",
                              f"turn until the front of the drone faces {local}{name}"))
        amount = abs(turn.by)
        clockwise = turn.by > 0
        if amount == 180 and self.chance(0.5):
            return self.pick(("turn around", "rotate 180 degrees", "do a 180-degree turn", "rotate 180°",
                              "spin around to face the other way", "rotate 180 degrees to face the opposite direction",
                              "turn around to face the way it came"))
        spin = self.pick(("clockwise", "clockwise", "to the right")) if clockwise else \
            self.pick(("counterclockwise", "counter-clockwise", "anticlockwise", "to the left"))
        side = "right" if clockwise else "left"
        angle = self.degrees(amount)
        return self.pick((f"turn {angle} {spin}", f"rotate {spin} by {angle}", f"yaw {angle} {spin}",
                          f"turn {side} {angle}", f"rotate {angle} {spin}", f"turn {side} by {angle}",
                          f"yaw the drone {angle} {spin}", f"rotate the drone {angle} {spin}"))

    def clause(self, step: Step, force_frame: bool = False) -> str:
        if isinstance(step, TakeOff):
            return self.pick(("take off", "take off", "lift off", "launch"))
        if isinstance(step, Land):
            return self.pick(("land", "land the drone", "touch down"))
        if isinstance(step, Turn):
            return self.turn(step, framed=force_frame)
        return self.move(step, force_frame)

    # joining clauses ---------------------------------------------------------------------------
    @staticmethod
    def gerund(clause: str) -> str | None:
        first, _, rest = clause.partition(" ")
        if first not in GERUNDS:
            return None
        return f"{GERUNDS[first]} {rest}".strip()

    def sequence(self, clauses: list[str]) -> str:
        if len(clauses) == 1:
            return capitalise(clauses[0]) + "."
        if len(clauses) == 2:
            a, b = clauses
            first_gerund = self.gerund(a)
            options = [f"{a}, then {b}.", f"{a} and then {b}.", f"{a}. Then {b}.", f"{a}. After that, {b}.",
                       f"first {a}, then {b}.", f"{a}, and next {b}."]
            if first_gerund:
                options += [f"after {first_gerund}, {b}.", f"{b} after {first_gerund}.",
                            f"once you finish {first_gerund}, {b}."]
            second_gerund = self.gerund(b)
            if second_gerund:
                options.append(f"{a} before {second_gerund}.")
            return capitalise(self.pick(options))
        style = self.rng.randrange(4)
        if style == 0:
            middle = [f"{self.pick(('Then', 'Next,', 'After that,', 'Then'))} {c}." for c in clauses[1:-1]]
            return " ".join([f"First, {clauses[0]}."] + middle + [f"Finally, {clauses[-1]}."])
        if style == 1:
            return capitalise(", then ".join(clauses[:-1]) + f", and finally {clauses[-1]}.")
        if style == 2:
            return capitalise(", ".join(clauses[:-1]) + f", and then {clauses[-1]}.")
        return capitalise("; ".join(clauses[:-1]) + f"; then {clauses[-1]}.")

    # squares -----------------------------------------------------------------------------------
    def _legs(self, square: Square) -> str:
        words = [self.direction(leg, square.frame, square.compass_words) for leg in square.legs]
        words = [w.replace("to the ", "") for w in words]
        with_distance = [f"{self.length(square.side)} {w}" for w in words]
        return self.pick((
            f"by moving {words[0]}, {words[1]}, {words[2]}, and {words[3]}",
            f"going {words[0]}, then {words[1]}, then {words[2]}, then {words[3]}",
            f"({words[0]}/{words[1]}/{words[2]}/{words[3]})",
            f"in the order {words[0]}, {words[1]}, {words[2]}, {words[3]}",
            f"by flying {with_distance[0]}, then {with_distance[1]}, then {with_distance[2]}, and then {with_distance[3]}",
        ))

    def _square_shape(self, side: int) -> str:
        return self.pick((f"fly a square with {self.length_adjective(side)} sides",
                          f"fly in a square pattern with {self.length_adjective(side)} sides",
                          f"fly a {self.length_adjective(side)} square",
                          f"trace a square of {self.length(side)} per side",
                          f"fly a square path with sides of {self.length(side)}",
                          f"complete a {self.length_adjective(side)} square loop"))

    def heading_rule(self, rule: str, both: bool = False) -> str:
        scope = self.pick((" in both squares", " for both squares", " throughout", " for all squares",
                           " on each side of the squares", " for the two squares")) if both else ""
        if rule != "none" and self.chance(0.35):
            return self._composed_heading_rule(rule, lead=not both) + scope
        options = {
            "travel": (f"make sure the drone faces the direction it is flying{scope}",
                       f"keep the nose pointed along the direction of travel{scope}",
                       f"the drone should always face where it is going{scope}",
                       f"orient the drone to the flying direction{scope}",
                       f"keep the heading aligned with the direction of motion on every side{scope}",
                       f"make sure the drone is oriented in the flying direction{scope}",
                       f"keep the drone's nose pointed in the direction of motion along each side{scope}"),
            "opposite": (f"keep the drone facing opposite to the direction of travel{scope}",
                         f"fly each side tail first, facing away from the direction of motion{scope}",
                         f"make sure the drone is oriented opposite to the way it moves{scope}",
                         f"point the nose backward relative to the flying direction{scope}",
                         f"make sure the drone is oriented against the flying direction{scope}",
                         f"keep the drone's tail pointed in the direction of motion along each side{scope}"),
            "inside": (f"on each side, face perpendicular to the direction of motion, toward the inside of the square{scope}",
                       f"keep the nose pointing into the square, perpendicular to each side, to examine the area{scope}",
                       f"to inspect the enclosed area, yaw so the drone faces the interior of the square on every side{scope}",
                       f"orient the drone perpendicular to its moving direction so it looks at the inner area{scope}",
                       f"make sure the drone is oriented perpendicular to the flying direction, toward the inside{scope}",
                       f"keep the drone's heading perpendicular to the direction of motion on each side so the camera looks into the square{scope}"),
            "none": (f"keep the heading unchanged{scope}", f"do not rotate while flying the square{scope}",
                     f"hold the current heading{scope}"),
        }[rule]
        return self.pick(options)

    def _composed_heading_rule(self, rule: str, lead: bool) -> str:
        """The rule as "<keep the heading> <relation> <the direction of motion>", where only the
        relation word tells the rules apart."""
        opening = self.pick(("", "throughout the square flight, ", "while flying along each side, ",
                             "on every side, ", "during the whole square, ")) if lead else ""
        subject = self.pick(("keep the drone's heading", "keep the drone's body orientation", "keep the nose",
                             "hold the drone's yaw", "keep the drone oriented", "make sure the heading stays"))
        relation = self.pick(COMPOSED_RULE_RELATIONS[rule])
        motion = self.pick(("its current direction of travel", "its direction of motion", "the flight direction",
                            "the current flying direction", "the direction it is moving"))
        purpose = f" {self.pick(COMPOSED_RULE_PURPOSES[rule])}" if self.chance(0.4) else ""
        return f"{opening}{subject} {relation} {motion}{purpose}"

    def square(self, square: Square, force_frame: bool, held: float | None, state_rule: bool = True) -> str:
        frame = f" {self.frame(square.frame)}" if (square.frame_stated or force_frame) else ""
        if square.frame == "body" and square.heading in ("turn-right", "turn-left"):
            side = "right" if square.heading == "turn-right" else "left"
            body = frame or f" {self.frame('body')}"
            return self.pick((
                f"{self._square_shape(square.side)} by flying forward{body} and turning {side} at each corner",
                f"fly forward {self.length(square.side)}{body} along each side of a square, making a 90-degree {side} turn at every corner",
                f"{self._square_shape(square.side)}: move forward{body}, then turn {side} at each corner",
            ))
        text = f"{self._square_shape(square.side)} {self._legs(square)}{frame}"
        if held is not None:
            name = HEADING_NAMES[held]
            text += self.pick((f" while continuously facing {name}", f", keeping the nose pointed {name} the whole time",
                               f" without changing the {name} heading"))
        elif state_rule and (square.heading != "none" or self.chance(0.2)):
            text += f". {capitalise(self.heading_rule(square.heading))}"
        return text

    def related_square(self, square: Square, previous: Square, rule_deferred: bool = False) -> str:
        """``rule_deferred``: the first square's heading rule was not stated, so state it for both."""
        same_rule = square.heading == previous.heading
        if square.relation == "repeat":
            text = self.pick(("fly the same square again", "repeat the same square pattern",
                              "fly the same pattern a second time", "do the square once more"))
        elif square.relation == "reverse":
            text = self.pick(("fly the same square in reverse order", "retrace the square backwards",
                              "fly the square again in the opposite direction", "fly the square pattern in reverse"))
        else:
            axis = square.relation[-1].upper()
            line = "north-south" if axis == "X" else "east-west"
            text = self.pick((f"fly a second square that is symmetric to the first about the {axis}-axis",
                              f"mirror the square across the world {axis} axis and fly it",
                              f"fly a mirror image of the first square, reflected across the {line} line through the start"))
        if rule_deferred:
            return text + f". {capitalise(self.heading_rule(square.heading, both=True))}"
        if square.heading != "none" and same_rule:
            choice = self.rng.randrange(3)
            if choice == 0:
                return text + f", and {self.heading_rule(square.heading, both=True)}"
            if choice == 1:
                return text + self.pick(SAME_RULE_AGAIN)
        if square.heading != "none" or not same_rule:
            rule = self.heading_rule(square.heading)
            if not same_rule and self.chance(0.5):
                return text + f". {self.pick(('For the second square', 'On the second square', 'While flying the second square'))}, {rule}"
            return text + f". {capitalise(rule)}"
        return text

    def figure8(self, first: Square, second: Square) -> str:
        side = first.side
        parts = [self.pick((f"fly a figure 8 on a flat horizontal plane with {self.length_adjective(side)} squares",
                            f"trace a figure-eight made of two {self.length_adjective(side)} squares on a level plane",
                            f"fly a figure-of-8 pattern of two adjoining squares, each side {self.length(side)}",
                            f"fly a level figure-8 path of two {self.length_adjective(side)} squares"))]
        # the squares are called first and second, or after the side they lie on
        names = ("first", "second") if self.chance(0.5) else (first.quadrant[0], second.quadrant[0])
        for name, square in zip(names, (first, second)):
            where = self.pick(QUADRANT_NAMES[square.quadrant])
            start = self.direction(square.legs[0], "world", square.compass_words).replace("to the ", "")
            parts.append(self.pick((f"the {name} square is on your {where} side and starts by moving {start}",
                                    f"the {name} square lies to your {where}; begin it by flying {start}",
                                    f"put the {name} square on your {where} side, starting {start}",
                                    f"the {name} square sits to your {where}, and its first leg goes {start}",
                                    f"fly the {name} square on your {where} side, starting by moving {start}")))
        if first.heading == second.heading:
            if first.heading != "none" or self.chance(0.3):
                parts.append(self.heading_rule(first.heading, both=True))
        else:
            for name, square in zip(names, (first, second)):
                parts.append(f"for the {name} square, {self.heading_rule(square.heading)}")
        return parts[0] + ". " + ". ".join(capitalise(p) for p in parts[1:])

    # squares as operators say them (Square.spelled) ----------------------------------------------
    def _sense(self, square: Square) -> str:
        return "clockwise" if square.clockwise else self.pick(("counter-clockwise", "anticlockwise", "counterclockwise"))

    def _operator_rule(self, rule: str) -> str:
        return self.pick(OPERATOR_SQUARE_RULES[rule])

    def spelled_square(self, square: Square, previous: Square | None, held: float | None) -> str:
        """"fly a 6 m square clockwise from north, nose along every leg"; a second square "a second
        6 m square counter-clockwise from west" or by its legs (the sentence joiner says "then")."""
        adj, wise, start = self.length_adjective(square.side), self._sense(square), COMPASS[square.legs[0]]
        dirs = [COMPASS[leg] for leg in square.legs]
        a = "an" if adj.startswith(("8", "11", "18", "eight", "eleven", "eighteen")) else "a"
        if previous is None:
            text = self.pick((f"fly {a} {adj} square {wise} from {start}", f"{adj} square, {wise}, starting {start}",
                              f"fly a square with sides of {self.length(square.side)}, {wise}, first leg {start}",
                              f"fly {a} {adj} square going {dirs[0]}, {dirs[1]}, {dirs[2]} and {dirs[3]}",
                              f"fly {a} {adj} square: {', '.join(dirs)}"))
        else:
            lead = self.pick(("a second", "another"))
            options = [f"{lead} {adj} square {wise} from {start}",
                       f"{lead} {adj} square going {dirs[0]}, {dirs[1]}, {dirs[2]} and {dirs[3]}"]
            if square.side == previous.side:
                options += [f"the second one {wise} from {start}", f"the second square {', '.join(dirs)}",
                            f"fly it again going {dirs[0]}, {dirs[1]}, {dirs[2]}, {dirs[3]}"]
            text = self.pick(options)
        if held is not None:
            return text + self.pick((f", facing {HEADING_NAMES[held]} throughout", f", nose held {HEADING_NAMES[held]}"))
        changed = previous is not None and previous.heading != square.heading
        if square.heading != "none" or changed or self.chance(0.6):
            text += f", {self._operator_rule(square.heading)}"
        return text

    def spelled_figure8(self, first: Square, second: Square) -> str:
        """"figure-eight of two 6 m squares through the start: the first clockwise from north, the
        second counter-clockwise from west"."""
        adj = self.length_adjective(first.side)
        said = [f"{self._sense(sq)} from {COMPASS[sq.legs[0]]}" if self.chance(0.7)
                else ", ".join(COMPASS[leg] for leg in sq.legs) for sq in (first, second)]
        text = self.pick((f"fly a figure-eight of two {adj} squares through the start: the first {said[0]}; the second {said[1]}",
                          f"figure-8, {adj} squares, crossing where you are now: first {said[0]}; then {said[1]}",
                          f"two {adj} squares forming a figure 8 through the start, first {said[0]}; then {said[1]}",
                          f"fly a figure-eight made of two {adj} squares whose corners touch at your start point: "
                          f"the first {said[0]}; the second {said[1]}"))
        if first.heading == second.heading:
            if first.heading != "none" or self.chance(0.6):
                text += f"; {self._operator_rule(first.heading)}"
        else:
            text += f"; the first {self._operator_rule(first.heading)}, the second {self._operator_rule(second.heading)}"
        return text

    # whole instructions ------------------------------------------------------------------------
    def _pieces(self, spec: TaskSpec, scenario: str | None) -> list[tuple[str, str]]:
        """(kind, text) per step group: "simple" clauses are joined later, "sentence" ones stand alone."""
        force = scenario is not None
        pieces: list[tuple[str, str]] = []
        steps = list(spec.steps)
        index = 0
        previous_square: Square | None = None
        rule_deferred = False
        while index < len(steps):
            step = steps[index]
            if isinstance(step, Square):
                if step.spelled and step.relation == "figure-8":
                    pieces[-1] = ("sentence", self.spelled_figure8(previous_square, step))
                elif step.spelled:
                    pieces.append(("sentence", self.spelled_square(
                        step, previous_square if step.relation else None, spec.held_heading)))
                elif step.relation == "figure-8":
                    pieces[-1] = ("sentence", self.figure8(previous_square, step))
                elif step.relation and previous_square is not None:
                    pieces.append(("sentence", self.related_square(step, previous_square, rule_deferred)))
                else:
                    related = next((s for s in steps[index + 1:] if isinstance(s, Square)), None)
                    rule_deferred = (related is not None and related.relation not in (None, "figure-8")
                                     and related.heading == step.heading != "none" and self.chance(0.4))
                    pieces.append(("sentence", self.square(step, force, spec.held_heading,
                                                           state_rule=not rule_deferred)))
                if scenario and self.chance(0.3) and step.relation != "figure-8":
                    kind, text = pieces[-1]
                    if "." not in text:
                        pieces[-1] = (kind, f"{text} {self.pick(SQUARE_PURPOSES).format(thing=scenario)}")
                previous_square = step
            elif isinstance(step, TakeOff) and index + 1 < len(steps) and isinstance(steps[index + 1], Move) \
                    and steps[index + 1].direction == "up" and self.chance(0.7):
                climb = self.move(steps[index + 1], force)
                if scenario and self.chance(0.5):
                    climb += " " + self.pick(CLIMB_PURPOSES).format(thing=scenario)
                pieces.append(("simple", f"{self.clause(step)} and {climb}"))
                index += 1
            else:
                if isinstance(step, Move) and step.frame == "world" and previous_square is not None \
                        and step.direction not in ("up", "down"):
                    text = self.move(step, force, shift=True)
                else:
                    text = self.clause(step, force)
                if scenario and self.chance(0.35) and not isinstance(step, (TakeOff, Land)):
                    purposes = TURN_PURPOSES if isinstance(step, Turn) else \
                        DIAGONAL_PURPOSES if step.angle is not None else \
                        CLIMB_PURPOSES if step.direction == "up" else MOVE_PURPOSES
                    corner = self.corner(step) if isinstance(step, Move) and step.angle is not None else ""
                    text += " " + self.pick(purposes).format(thing=scenario, corner=corner)
                if scenario and isinstance(step, Move) and step.angle is None and step.direction not in ("up", "down") \
                        and self.chance(0.2):
                    text = f"{self.pick(LEADING_HOLD_PHRASES)}, {text}" if self.chance(0.4) else \
                        f"{text}, {self.pick(HOLD_PHRASES)}"
                pieces.append(("simple", text))
            index += 1
        return pieces

    def _join(self, pieces: list[tuple[str, str]]) -> str:
        sentences: list[str] = []
        pending: list[str] = []
        for kind, text in pieces:
            if kind == "simple":
                pending.append(text)
                continue
            if pending:
                sentences.append(self.sequence(pending))
                pending = []
            lead = self.pick(("", "then ", "next, ", "after that, ")) if sentences else ""
            sentences.append(capitalise(lead + text) + ".")
        if pending:
            sentences.append(self.sequence(pending))
        return " ".join(sentences)

    def instruction(self, spec: TaskSpec) -> str:
        return self._join(self._pieces(spec, None))

    def scenario(self, spec: TaskSpec) -> str:
        """A real-world rewording: same actions, the frame stated for every movement."""
        site, thing = self.pick(SITES)
        stated = TaskSpec(spec.family, spec.complexity,
                          tuple(replace(s, frame_stated=True) if isinstance(s, (Move, Square)) else s
                                for s in spec.steps), spec.held_heading)
        body = self._join(self._pieces(stated, thing))
        tone = self.rng.randrange(4)
        opener = self.pick(OPENERS).format(site=site)
        first_move = next((s for s in spec.steps if isinstance(s, (Move, Square))), None)
        if isinstance(first_move, Move) and first_move.angle is not None and self.chance(0.4):
            opener = self.pick(("Inspect the {corner} corner of {thing} at {site}.",
                                "The {corner} corner of {thing} at {site} needs a closer look.",
                                "Photograph the {corner} corner of {thing} at {site}.")).format(
                corner=self.corner(first_move), thing=thing, site=site)
        closer = self.pick(CLOSERS).format(thing=thing)
        if tone == 0:
            return f"{opener} {body}"
        if tone == 1:
            return f"{opener} {body} {closer}".strip()
        if tone == 2:
            return f"Please help with {site}. {body}".strip()
        return f"{body} This is for {site}, {self.pick(('so be careful', 'so fly carefully', 'keep it tidy'))}."


# compositional wording -----------------------------------------------------------------------------
# Instructions for compositional specs are built from independent parts: one clause per step (each
# from a family of clause templates, with its own synonyms, units and number words), a repetition
# count, references to earlier steps, and an ordering form that joins the clauses, possibly in an
# order other than the flight order ("..., but first ...", "as your last move, ..."). Every part
# records a template id; the instruction's form id is the ordering form plus its clauses' ids.
ORDINALS = ("first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth")
COMPASS_POINTS = {0.0: "north", 45.0: "north-east", 90.0: "east", 135.0: "south-east", 180.0: "south",
                  225.0: "south-west", 270.0: "west", 315.0: "north-west"}
CARDINAL = {0.0: "north", 90.0: "east", 180.0: "south", 270.0: "west"}
WORLD_AXIS = {"forward": ("+x", "positive x"), "backward": ("-x", "negative x"),
              "right": ("+y", "positive y"), "left": ("-y", "negative y")}
MORE_GERUNDS = {"strafe": "strafing", "sidestep": "sidestepping", "advance": "advancing", "back": "backing",
                "cover": "covering", "come": "coming", "return": "returning", "retrace": "retracing",
                "repeat": "repeating", "trace": "tracing", "dive": "diving", "pivot": "pivoting",
                "swing": "swinging", "nudge": "nudging", "get": "getting", "bring": "bringing",
                "increase": "increasing", "reduce": "reducing", "zig-zag": "zig-zagging", "undo": "undoing",
                "head": "heading", "fly": "flying", "climb": "climbing", "go": "going", "pull": "pulling",
                "change": "changing", "reverse": "reversing", "double": "doubling", "run": "running"}
SHAPE_HOLD = ("without turning", "keeping the current heading", "holding the heading it has",
              "with the nose kept where it points now", "without yawing at all", "never changing heading")
# the direction words of the legs of shapes flown without turning, by bearing (tasks.Shape)
PLANE_LEG_WORDS = {"body": {0.0: "forward", 90.0: "right", 180.0: "back", 270.0: "left"},
                   "vertical": {0.0: "forward", 90.0: "up", 180.0: "back", 270.0: "down"}}
SHAPE_RULES = {
    "travel": ("facing the direction of travel", "nose first on every leg", "always facing where it is going",
               "turning to face along each leg", "pointing the nose along each side"),
    "tail": ("tail first", "flying each leg backwards, tail leading", "facing away from the direction of travel",
             "with its back to the direction of motion", "facing opposite to the way it moves on each leg"),
    "inward": ("facing the inside", "keeping the nose toward the middle of the shape", "facing inward on every side",
               "with the camera looking into the shape", "facing the centre side of each leg"),
    "outward": ("facing outward", "keeping the nose pointed away from the middle", "facing out on every side",
                "with the camera looking out from the shape", "facing away from the inside on each leg"),
}
WRAPPERS = (("", "", "plain"), ("please ", "", "please"), ("", ", please", "please-end"),
            ("I need the drone to ", "", "need"), ("can you ", "?", "can-you"), ("okay, ", "", "okay"),
            ("go ahead and ", "", "go-ahead"), ("I'd like you to ", "", "like"), ("drone: ", "", "prefix"),
            ("next task: ", "", "task"), ("here is the plan: ", "", "plan"), ("", "", "plain2"))


class Composer(Realiser):
    """Wording of compositional specs. ``instruction`` and ``scenario`` return (text, form id, tags).

    ``terse_share``: the share of instructions spoken in the terse register, a direction word and a
    bare number per step ("up 5, north 3, yaw right 40, forward 2"), each step in it with
    ``TERSE_STEP`` probability; at 0 no draw is made for it, so the texts are those drawn before it.

    Revision 5 says a repeated group of several steps only with its count after it ("...; do those
    four steps twice"): a count before it ("twice over: A, B and then C, then D") leaves open where
    the group ends when more steps follow, joined the same way."""

    TERSE_STEP = 0.8

    def __init__(self, rng: random.Random, terse_share: float = 0.0, revision: int = 1):
        super().__init__(rng, revision)
        self.terse_share = terse_share
        self._terse = False

    # small helpers ----------------------------------------------------------------------------
    def _t(self, options: list[tuple[str, str]]) -> tuple[str, str]:
        """A (template id, text) pick: ``options`` holds (id, text) pairs."""
        tid, text = self.pick(options)
        return text, tid

    def _compass(self, bearing: float) -> str:
        return COMPASS_POINTS[wrap(bearing)]

    def _dir(self, direction: str, frame: str, compass: bool) -> str:
        word = self.direction(direction, frame, compass)
        return word

    def times_word(self, n: int) -> str:
        return {2: self.pick(("twice", "two times", "2 times")), 3: self.pick(("three times", "3 times", "thrice")),
                4: self.pick(("four times", "4 times"))}.get(n, f"{n} times")

    def _gerund(self, clause: str) -> str | None:
        first, _, rest = clause.partition(" ")
        word = MORE_GERUNDS.get(first) or GERUNDS.get(first)
        return f"{word} {rest}".strip() if word else None

    def _terse_step(self) -> bool:
        return self._terse and self.chance(self.TERSE_STEP)

    def _terse_move(self, move: Move) -> tuple[str, str] | None:
        """"up 5", "north 3", "left 2": a horizontal world move only where it names a compass point."""
        if move.direction in ("up", "down"):
            words = ("up", "climb", "rise") if move.direction == "up" else ("down", "descend", "drop")
        elif move.frame == "world":
            if not move.compass_words:
                return None
            words = (COMPASS[move.direction],)
        else:
            words = TERSE_BODY_WORDS[move.direction]
        n = self.bare_number(move.distance)
        return self._t([(f"tm{i}", t) for i, t in enumerate([f"{w} {n}" for w in words] + [f"{n} {words[0]}"])])

    def _terse_turn(self, turn: Turn) -> tuple[str, str]:
        """"yaw right 40", "left 90"."""
        side = "right" if turn.by > 0 else "left"
        n = f"{abs(turn.by):g}"
        forms = list(enumerate((f"yaw {side} {n}", f"turn {side} {n}", f"{side} {n}", f"rotate {side} {n}")))
        if self.revision >= 2:  # a bare "right 15" is also the terse 15 m strafe
            del forms[2]
        return self._t([(f"tt{i}", t) for i, t in forms])

    # clauses per step -------------------------------------------------------------------------
    def c_move(self, move: Move) -> tuple[str, str]:
        if move.angle is not None:
            return self.c_slant(move)
        if self._terse_step() and (terse := self._terse_move(move)):
            return terse
        d = self.length(move.distance)
        if move.direction in ("up", "down"):
            up = move.direction == "up"
            return self._t([(f"v{i}", t) for i, t in enumerate((
                f"climb {d}" if up else f"descend {d}", f"go {'up' if up else 'down'} {d}",
                f"{'ascend' if up else 'drop'} {d}", f"{'rise' if up else 'sink'} by {d}",
                f"{'gain' if up else 'lose'} {d} of altitude" if up else f"lose {d} of height",
                f"{'increase' if up else 'reduce'} the altitude by {d}", f"{d} {'up' if up else 'down'}",
                f"fly {'up' if up else 'down'} {d}", f"move {'upward' if up else 'downward'} {d}",
                f"{'climb' if up else 'descend'} another {d}", f"bring the drone {'up' if up else 'down'} {d}"))])
        if move.frame == "world":
            if move.compass_words:
                w = self.pick(COMPASS_WORDS[COMPASS[move.direction]])
                bare = COMPASS[move.direction]
                return self._t([(f"w{i}", t) for i, t in enumerate((
                    f"fly {d} {w}", f"go {w} {d}" if not w.startswith("to the") else f"go {d} {w}",
                    f"head {bare} for {d}", f"{d} {bare}", f"move {d} {w}", f"travel {d} due {bare}",
                    f"fly {bare} {d}", f"cover {d} heading {bare}", f"shift {d} {w}",
                    f"make a {self.length_adjective(move.distance)} move {w}"))])
            axis, words = WORLD_AXIS[move.direction]
            frame = self.frame("world")
            return self._t([(f"wa{i}", t) for i, t in enumerate((
                f"fly {d} {self.pick(AXIS_WORDS[move.direction])} {frame}",
                f"{frame}, move {d} {self.pick(AXIS_WORDS[move.direction])}",
                f"move {d} along {axis} in the world frame", f"go {d} in the {words} direction of the world frame",
                f"translate {d} along the world {words} axis"))])
        w = self.pick(AXIS_WORDS[move.direction])
        options = [f"fly {w} {d}", f"fly {d} {w}", f"move {w} {d}", f"go {w} for {d}", f"{d} {w}",
                   f"travel {d} {w}", f"cover {d} {w}", f"head {w} {d}"]
        if move.direction in ("left", "right"):
            options += [f"strafe {move.direction} {d}", f"slide {d} to the {move.direction}",
                        f"sidestep {d} {move.direction}", f"move {d} to the drone's {move.direction}"]
        elif move.direction == "forward":
            options += [f"advance {d}", f"fly {d} straight ahead", f"push forward {d}"]
        else:
            options += [f"back up {d}", f"reverse {d}", f"fly {d} backwards without turning"]
        text, tid = self._t(list(enumerate(options)))
        tid = f"b{tid}"
        if self.chance(0.3):
            text, tid = self.framed(text, self.frame("body")), tid + "f"
        return text, tid

    def c_slant(self, move: Move) -> tuple[str, str]:
        d = self.length(move.distance)
        angle = self.degrees(move.angle)
        up = move.vertical == "up"
        where = COMPASS[move.direction] if move.frame == "world" else self.pick(AXIS_WORDS[move.direction])
        toward = f"toward the {where}" if move.frame == "world" else where
        above = "above" if up else "below"
        climbing = self.pick(("climbing", "rising")) if up else self.pick(("descending", "sinking"))
        options = [
            f"fly {d} {toward} along a line {angle} {above} the horizontal",
            f"{'climb' if up else 'descend'} {toward} at {angle} for {d}",
            f"cover {d} {toward}, {climbing} at {angle} {above} the horizontal",
            f"head {where} on a path tilted {angle} {'up' if up else 'down'} from level, for {d}",
            f"fly a {self.length_adjective(move.distance)} slanted leg {toward}, {angle} {above} horizontal",
            f"go {where} for {d} on a {int(move.angle)}-degree {'climb' if up else 'descent'}",
            f"{'climb' if up else 'dive'} at an angle of {angle} {toward}, covering {d} along the slope",
            f"move {d} {toward} at {angle} {'upward' if up else 'downward'} from the horizontal",
        ]
        if self.revision >= 2:
            options += [f"{'climb' if up else 'descend'} {toward} at {angle} {above} the horizontal, {d} of travel",
                        f"{'climb' if up else 'descend'} at {angle} {above} level while moving {where}, {d} along the path",
                        f"fly {where} on a {int(move.angle)}-degree {'climb' if up else 'descent'}, {d} of travel"]
        text, tid = self._t(list(enumerate(options)))
        tid = f"s{tid}"
        if move.frame == "body" and self.chance(0.35):
            text, tid = self.framed(text, self.frame("body")), tid + "f"
        return text, tid

    def c_offset(self, offset: Offset) -> tuple[str, str]:
        world = offset.frame == "world"
        parts = []
        for value, (plus, minus) in zip((offset.forward, offset.right),
                                        (("north", "south"), ("east", "west")) if world else
                                        (("forward", "back"), ("right", "left"))):
            if value:
                parts.append(f"{self.length(abs(value))} {plus if value > 0 else minus}")
        if offset.up:
            parts.append(f"{self.length(abs(offset.up))} {'up' if offset.up > 0 else 'down'}")
        said = list(parts)
        if self.revision >= 2 and len(said) > 1 and self.chance(0.4):
            self.rng.shuffle(said)
        listed = said[0] if len(said) == 1 else (", ".join(said[:-1]) + f" and {said[-1]}")
        markers = ("at the same time", "simultaneously", "all at once", "in a single straight move",
                   "in one straight line", "as one diagonal move", "in one go")
        if self.revision >= 2:
            markers += ("together", "as one move", "in one motion")
        together = self.pick(markers)
        options = [f"fly {listed} {together}", f"move {listed} {together}", f"{together}, fly {listed}",
                   f"fly straight to the point {listed} of where you are", f"go diagonally {listed}",
                   f"make one straight move of {listed}", f"fly diagonally: {listed}, {together}"]
        if offset.up and len(parts) == 2:
            horizontal = parts[0]
            rise = self.length(abs(offset.up))
            verb = "climbing" if offset.up > 0 else "descending"
            options += [f"fly {horizontal} while {verb} {rise}, in one straight line",
                        f"{'climb' if offset.up > 0 else 'descend'} {rise} as you fly {horizontal}, {together}"]
        if self.revision >= 2 and len(said) == 2:
            options += [f"fly {said[0]} and, {together}, {said[1]}", f"one move: {said[0]} while going {said[1]}",
                        f"go {said[0]} and {said[1]} {together}"]
        text, tid = self._t(list(enumerate(options)))
        tid = f"o{offset.axes}.{tid}"
        if not world and self.chance(0.4):
            text, tid = self.framed(text, self.frame("body")), tid + "f"
        elif world and self.chance(0.25):
            text, tid = self.framed(text, self.frame("world")), tid + "f"
        return text, tid

    def _side_to(self, heading: float, yaw: float | None) -> tuple[str, str] | None:
        """("right", "clockwise") where the short way from ``yaw`` to ``heading`` is clockwise; None
        where the side is not told (no yaw known, already there, or half a turn either way)."""
        if self.revision < 3 or yaw is None:
            return None
        delta = wrap(heading - yaw)
        if delta in (0.0, 180.0):
            return None
        if delta < 180.0:
            return "right", "clockwise"
        return "left", self.pick(("counterclockwise", "anticlockwise", "counter-clockwise"))

    def c_turn(self, turn: Turn, yaw: float | None = None, previous: Step | None = None) -> tuple[str, str]:
        """``yaw``: the heading before the turn, where known (revision 3 says an absolute turn's side);
        ``previous``: the step before it (revision 3 says a turn after a turn as "a further ...")."""
        if turn.back == "start":
            return self._t([(f"hb{i}", t) for i, t in enumerate((
                "turn back to the heading you started with", "face the way you were facing at the start",
                "return to your original heading", "rotate back to the starting heading",
                "yaw back to your initial heading", "point the nose where it pointed at the start"))])
        if turn.back == "came":
            return self._t([(f"fb{i}", t) for i, t in enumerate((
                "face back the way you came", "turn to face where you came from",
                "point the nose back along the path you just flew", "look back toward the point you left",
                "turn round to face your previous position"))])
        if turn.to is not None:
            if turn.as_heading_number:
                deg = f"{turn.to:g}"
                forms = (f"turn to heading {deg}", f"set the heading to {deg} degrees", f"yaw to {deg}°",
                         f"rotate to a heading of {deg} degrees")
                if self.revision >= 2:
                    bearing = f"{int(turn.to):03d}"
                    forms += (f"turn to bearing {bearing}", f"set heading {bearing}", f"come to heading {bearing}",
                              f"heading {bearing}")
                if side := self._side_to(turn.to, yaw):
                    word, spin = side
                    forms += (f"yaw {word} to heading {deg}", f"rotate {spin} to {deg} degrees",
                              f"turn {word} onto {bearing}", f"come {word} to heading {bearing}")
                return self._t([(f"hn{i}", t) for i, t in enumerate(forms)])
            name = COMPASS_POINTS[turn.to]
            forms = (f"face {name}", f"turn to face {name}", f"point the nose {name}", f"yaw until you face {name}",
                     f"rotate to face due {name}", f"set the heading to {name}", f"turn toward the {name}",
                     f"orient the drone {name}", f"swing round to face {name}")
            if side := self._side_to(turn.to, yaw):
                word, spin = side
                forms += (f"turn {word} to face {name}", f"swing {word} round to {name}",
                          f"turn {spin} until you face {name}", f"yaw {word} to {name}")
            return self._t([(f"h{i}", t) for i, t in enumerate(forms)])
        if self._terse_step():
            return self._terse_turn(turn)
        amount = abs(turn.by)
        right = turn.by > 0
        side = "right" if right else "left"
        spin = self.pick(("clockwise",)) if right else self.pick(("counterclockwise", "anticlockwise", "counter-clockwise"))
        deg = self.degrees(amount)
        options = [f"turn {side} {deg}", f"turn {deg} to the {side}", f"rotate {deg} {spin}",
                   f"yaw {spin} by {deg}", f"turn {spin} {deg}", f"pivot {side} by {deg}",
                   f"swing the nose {deg} to the {side}", f"rotate {side} {deg}"]
        if amount == 90:
            options += [f"make a quarter turn to the {side}", f"turn 90 {side}"]
        if amount == 180:
            options += ["turn around", "do a half turn", "spin round to face the other way"]
        if self.revision >= 2:
            fraction = {45: "an eighth of a turn", 90: "a quarter turn", 180: "a half turn"}.get(amount)
            if fraction:
                options += [f"{fraction} {side}", f"{fraction} {spin}"] + \
                    ([f"make {fraction} to the {side}"] if amount != 90 else [])
        if self.revision >= 3:
            if amount == 180:
                options.append(f"turn a full half-circle to the {side}")
            if isinstance(previous, Turn) and previous.by is not None and (previous.by > 0) == right:
                options += [f"turn a further {deg} {spin}", f"{deg} further to the {side}",
                            f"keep turning {side}, another {deg}"]
        text, tid = self._t(list(enumerate(options)))
        return text, f"t{tid}"

    def c_shape(self, shape: Shape, previous: Step | None) -> tuple[str, str]:
        turn_word = "right" if shape.sense > 0 else "left"
        wise = "clockwise" if shape.sense > 0 else self.pick(("counterclockwise", "anticlockwise"))
        if shape.along_body_axes:
            return self._plane_shape(shape)
        if shape.heading == "turn":
            ext = self.degrees(shape.exterior)
            if shape.kind == "rectangle":
                w, h = shape.lengths[:2]
                name = f"a {self.number(w)} by {self.length(h)} rectangle"
                legs = f"{self.length(w)} forward, then {self.length(h)}, then {self.length(w)}, then {self.length(h)}"
            else:
                name = self._shape_name(shape)
                legs = f"{self.length(shape.lengths[0])} forward each side"
            options = [f"fly {name} in the body frame, turning {turn_word} {ext} at each corner",
                       f"fly {name} by flying forward and turning {turn_word} at every corner",
                       f"trace {name}: {legs}, turning {turn_word} {ext} at each corner",
                       f"relative to the drone, fly {name}, yawing {turn_word} at the corners"]
            text, tid = self._t(list(enumerate(options)))
            return text, f"{shape.kind}.b{tid}"
        rule, rid = self._shape_rule(shape, previous)
        if shape.kind == "zigzag":
            axis = self._compass(shape.start)
            side = self._compass(shape.start + 90 * shape.sense)
            n, leg, angle = self.number(shape.count), self.length(shape.lengths[0]), self.degrees(shape.angle)
            options = [f"fly a zig-zag toward the {axis} in {n} legs of {leg}, each {angle} off the {axis} line, the first one to the {side}",
                       f"zig-zag {axis}: {n} legs, {leg} each, alternating {angle} either side of {axis}, starting to the {side}",
                       f"fly {n} zig-zag legs of {leg} along a {axis} line, swinging {angle} each way, first toward the {side}",
                       f"do a {n}-leg zig-zag heading {axis}, legs of {leg} at {angle} to the line, beginning on the {side} side"]
            first, second = (wrap(b) for b in shape.bearings()[:2])
            if self.revision >= 4 and first in COMPASS_POINTS and second in COMPASS_POINTS:
                # the legs by their own compass words: a list of bearings, never one computed from the side
                a, b = COMPASS_POINTS[first], COMPASS_POINTS[second]
                options += [f"zig-zag {axis}: {leg} {a}, then {leg} {b}, and so on, {n} legs in all",
                            f"fly {n} legs of {leg}, alternately {a} and {b}, starting {a}",
                            f"alternate {self.length_adjective(shape.lengths[0])} legs {a} and {b}, {n} of them, the first {a}"]
        elif shape.kind in ("rectangle", "square") and shape.axis_aligned and self.chance(0.35):
            dirs = [CARDINAL[wrap(b)] for b in shape.bearings()]
            legs = ", ".join(f"{self.length(l)} {w}" for l, w in zip(shape.lengths, dirs))
            options = [f"fly a {shape.kind}: {legs}", f"fly a {shape.kind} by going {legs}",
                       f"trace a {shape.kind} ({legs})"]
        else:
            name = self._shape_name(shape)
            first = self._compass(shape.bearings()[0])
            options = [f"fly {name}, starting {first} and turning {turn_word} at each corner",
                       f"fly {name} {wise}, the first side heading {first}",
                       f"trace {name} {wise} starting with a leg to the {first}",
                       f"fly {name}: first side {first}, then turn {turn_word}"]
            if wrap(shape.bearings()[1]) in COMPASS_POINTS:
                second = self._compass(shape.bearings()[1])
                options.append(f"fly {name} whose first leg goes {first} and second goes {second}")
        text, tid = self._t(list(enumerate(options)))
        tid = f"{shape.kind}.{tid}"
        if rule:
            style = self.rng.randrange(2)  # after the shape, never before it (it would read as the previous step's)
            text = f"{text}, {rule}" if style == 0 else f"{text} ({rule})"
            tid += f".r{rid}.{style}"
        return text, tid

    def _plane_shape(self, shape: Shape) -> tuple[str, str]:
        """A square or rectangle on the drone's own axes without turning, or in the vertical plane:
        named by its legs' directions, since no compass word or turning sense says them."""
        words = [PLANE_LEG_WORDS[shape.frame][wrap(b)] for b in shape.bearings()]
        if shape.kind == "square" and self.chance(0.5):
            legs = ", ".join(words)
        else:
            legs = ", ".join(f"{self.length(n)} {w}" for n, w in zip(shape.lengths, words))
        if shape.kind == "rectangle":  # "long" and "wide" would name the sides by the wrong axes here
            a, b = (self.length(n) for n in shape.lengths[:2])
            name = self.pick((f"a {shape.lengths[0]} by {b} rectangle", f"a rectangle of {a} by {b}"))
        else:
            name = self._shape_name(shape)
        if shape.frame == "body":
            options = [f"fly {name} on the drone's own axes, {self.pick(SHAPE_HOLD)}: {legs}",
                       f"{self.pick(SHAPE_HOLD)}, fly {name} by going {legs}",
                       f"fly {name} relative to the nose, never yawing: {legs}",
                       f"trace {name} ({legs}) with the heading fixed"]
        else:
            options = [f"fly {name} in the vertical plane: {legs}",
                       f"fly {name} standing upright, going {legs}",
                       f"trace {name} on its edge, {legs}, without turning",
                       f"fly {name} up and down in the plane of the nose: {legs}"]
        text, tid = self._t(list(enumerate(options)))
        return text, f"{shape.kind}.{shape.frame}{tid}"

    def _shape_name(self, shape: Shape) -> str:
        if shape.kind == "rectangle":
            w, h = shape.lengths[:2]
            return self.pick((f"a {self.number(w)} by {self.length(h)} rectangle", f"a {w} m x {h} m rectangle",
                              f"a rectangle {self.length(w)} long and {self.length(h)} wide",
                              f"a {w}×{h} m rectangle with the {self.length_adjective(w)} sides first"))
        side = shape.lengths[0]
        if shape.kind == "polygon":
            noun = self.pick((f"regular {POLYGON_NAMES[shape.count]}", POLYGON_NAMES[shape.count],
                              f"{self.number(shape.count)}-sided regular polygon"))
        elif shape.kind == "square" and shape.start % 90 and self.revision >= 3 and self.chance(0.4):
            noun = "diamond"  # a square stood on its corner
        else:
            noun = {"square": "square", "triangle": self.pick(("triangle", "equilateral triangle"))}[shape.kind]
        article = "an" if noun[0] in "aeiou" else "a"
        return self.pick((f"{article} {noun} with {self.length_adjective(side)} sides",
                          f"{article} {self.length_adjective(side)} {noun}",
                          f"{article} {noun} of {self.length(side)} per side"))

    def _shape_rule(self, shape: Shape, previous: Step | None) -> tuple[str, str]:
        if shape.heading == "held":
            if isinstance(previous, Turn) and previous.to is not None and self.chance(0.5):
                name = COMPASS_POINTS[previous.to]
                return self.pick((f"still facing {name}", f"keeping the nose on {name} the whole time",
                                  f"holding the {name} heading")), "held-named"
            if self.chance(0.3):
                return "", "held-unsaid"
            return self.pick(SHAPE_HOLD), "held"
        return self.pick(SHAPE_RULES[shape.heading]), shape.heading

    def c_repeat(self, repeat: Repeat, previous: Step | None) -> tuple[str, str]:
        inner = [self.clause_of(s, None) for s in repeat.body]
        texts = [text for text, _ in inner]
        body = texts[0] if len(texts) == 1 else ", ".join(texts[:-1]) + f" and then {texts[-1]}"
        ids = "+".join(tid for _, tid in inner)
        n = repeat.times
        if repeat.scoped and len(inner) > 1:
            group = "the pair" if len(inner) == 2 else "those three steps" if len(inner) == 3 else \
                f"those {self.number(len(inner))} steps"
            t = self.times_word(n)
            if repeat.wording == "again":
                more = n - 1
                options = [f"{body}; then do {group} again", f"{body}; then repeat {group} once"] if more == 1 else \
                    [f"{body}; then repeat {group} {self.number(more)} more times",
                     f"{body}; then do {group} again, {self.times_word(more)} more"]
            elif self.revision >= 5:  # only the count after the group: a count before it leaves open where
                # the group ends when more steps follow it, joined the same way
                options = [f"{body}; fly {group} {t} in all", f"{body}; do {group} {t}",
                           f"{body}; {self.number(n)} rounds of {group}", f"{body}; {group}, {t} in total"]
                if len(inner) == 2 and all(isinstance(s, STRAIGHT_MOVES) for s in repeat.body):
                    options.append(f"{body}; do this pair of moves {t} in total")
                options += self._repeat_pictures(repeat, closed=True)
            else:
                options = [f"repeat {t}: {body}", f"do the following {t}: {body}", f"{t} in a row: {body}",
                           f"{body}; fly {group} {t} in all", f"{t} over: {body}"]
                if self.revision >= 2:  # the count after the group, naming it so that its scope is clear
                    options += [f"{body}; do {group} {t}", f"{self.number(n)} rounds of: {body}"]
                if self.revision >= 3:
                    options += [f"{body}; {self.number(n)} rounds of {group}", f"{body}; {group}, {t} in total"]
                    if len(inner) == 2 and all(isinstance(s, STRAIGHT_MOVES) for s in repeat.body):
                        options.append(f"{body}; do this pair of moves {t} in total")
                    options += self._repeat_pictures(repeat)
            text, tid = self._t(list(enumerate(options)))
            return text, f"rep.{repeat.wording}.s{tid}({ids})"
        if repeat.wording == "again":
            more = n - 1
            options = [f"{body}, then do it again", f"{body}, and then again", f"{body}, then once more",
                       f"{body}; repeat that once"] if more == 1 else \
                [f"{body}, then do it again {self.times_word(more)}", f"{body} and repeat that {self.number(more)} more times",
                 f"{body}, then again and again" if more == 2 else f"{body}, then {self.number(more)} more times"]
        elif repeat.wording == "twice":
            options = [f"{body} twice", f"twice, {body}", f"{body}, two times over", f"do this twice: {body}"]
        else:
            t = self.times_word(n)
            options = [f"{body}, {t}", f"{body} {t}", f"repeat {t}: {body}", f"{t} in a row, {body}",
                       f"do the following {t}: {body}", f"{body}, and do that {t} in total"]
            if len(inner) == 2:
                options.append(f"{body}; repeat the pair {t}")
            elif len(inner) == 3:
                options.append(f"{body}; repeat those three steps {t}")
            if self.revision >= 3:
                options += [f"{body}, {t} over"] + self._repeat_pictures(repeat)
        text, tid = self._t(list(enumerate(options)))
        return text, f"rep.{repeat.wording}.{tid}({ids})"

    def _repeat_pictures(self, repeat: Repeat, closed: bool = False) -> list[str]:
        """Repeats said by the figure they make (revision 3): "go forward in three 5 m steps", "make four
        90 degree left turns, climbing 2 m after each one", "a staircase of four steps, each ... and then ..."
        (not where ``closed``: a step after it could be read as the staircase's)."""
        body, n = repeat.body, repeat.times
        count = NUMBER_WORDS[n]  # in words: "4 45 degree turns" would run two numbers together
        if len(body) == 1 and isinstance(body[0], Move) and body[0].angle is None and body[0].frame == "body" \
                and body[0].direction not in ("up", "down"):
            move = body[0]
            w = self.pick(AXIS_WORDS[move.direction])
            adj = self.length_adjective(move.distance)
            return [f"go {w} in {count} steps of {self.length(move.distance)}", f"hop {w} in {count} {adj} steps",
                    f"fly {w} in {count} {adj} hops"]
        if len(body) == 2 and isinstance(body[0], Turn) and body[0].by is not None and isinstance(body[1], STRAIGHT_MOVES):
            gerund = self._gerund(self.clause_of(body[1], None)[0])
            if gerund and "," not in gerund:
                side = "right" if body[0].by > 0 else "left"
                return [f"make {count} {abs(body[0].by):g} degree {side} turns, {gerund} after each one"]
        if not closed and len(body) == 2 and all(isinstance(s, Move) and s.angle is None for s in body) \
                and [s.direction in ("up", "down") for s in body] == [False, True]:
            first, second = (self.clause_of(s, None)[0] for s in body)
            if "," not in first + second:
                return [f"make a staircase of {count} steps, each one: {first}, then {second}"]
        return []

    def _step_ref(self, index: int, steps: tuple[Step, ...]) -> tuple[str, str]:
        """A reference to the task's step ``index``: "the second move", "the first turn", "step 3"."""
        step = steps[index]
        if isinstance(step, Turn):
            order = [i for i, s in enumerate(steps) if isinstance(s, Turn)].index(index)
            return f"the {ORDINALS[order]} turn", "turn"
        if isinstance(step, (*STRAIGHT_MOVES, Altitude)) and self.chance(0.6):
            order = [i for i, s in enumerate(steps) if isinstance(s, (*STRAIGHT_MOVES, Altitude))].index(index)
            return f"the {ORDINALS[order]} move", "move"
        if isinstance(step, Shape) and [s.kind for s in steps if isinstance(s, Shape)].count(step.kind) == 1 \
                and self.chance(0.6):
            return f"the {'zig-zag' if step.kind == 'zigzag' else POLYGON_NAMES.get(step.count) if step.kind == 'polygon' else step.kind}", "shape"
        return (f"step {self.number(index + 1)}" if self.chance(0.5) else f"the {ORDINALS[index]} step"), "step"

    def c_again(self, again: Again, steps: tuple[Step, ...]) -> tuple[str, str]:
        ref, rid = self._step_ref(again.index, steps)
        options = [f"repeat {ref}", f"do {ref} again", f"fly {ref} once more", f"then {ref} again",
                   f"repeat {ref} exactly"]
        text, tid = self._t(list(enumerate(options)))
        return text, f"again.{rid}.{tid}"

    def c_return(self, ret: Return, steps: tuple[Step, ...], index: int) -> tuple[str, str]:
        if ret.target is None:
            options = ["come back", "return to where you started", "fly back to the start point",
                       "go straight back to the starting position", "return to your starting point",
                       "head straight back to where you began", "come back to the start in one straight line",
                       "fly directly back to the point you started from"]
            if self.revision >= 3 and not any(isinstance(s, Altitude) for s in steps):  # those say "above home" for the ground
                options += ["come straight home", "head home in a straight line", "fly straight home",
                            "make a beeline for your starting point", "go back home", "return home directly"]
            text, tid = self._t(list(enumerate(options)))
            return text, f"ret.{tid}"
        ref, rid = self._step_ref(ret.target, steps)
        gerund = None
        if isinstance(steps[ret.target], STRAIGHT_MOVES):
            gerund = self._gerund(self.clause_of(steps[ret.target], None)[0])
        options = [f"go back to where you were after {ref}", f"return to the point reached after {ref}",
                   f"fly straight back to the end of {ref}"]
        if gerund:
            options.append(f"return to where you were after {gerund}")
        text, tid = self._t(list(enumerate(options)))
        return text, f"retpt.{rid}.{tid}"

    def c_retrace(self, retrace: Retrace) -> tuple[str, str]:
        if retrace.straight_back:
            text, tid = self._t(list(enumerate((
                "come straight back", "fly straight back", "come back the same way", "undo that move",
                "fly that move back again", "reverse that last leg"))))
            return text, f"retr.back.{tid}"
        if retrace.everything:
            options = ["retrace your path", "go back the way you came", "come back the way you came",
                       "retrace your steps back to the start", "fly the same route back to the start, in reverse",
                       "return along the path you flew, last move first"]
            n = len(retrace.moves)
            if self.revision >= 3 and n >= 2:
                options += [f"reverse all {self.number(n)} moves, last one first",
                            "come home along the same route in reverse", "retrace your path to get home"]
                if n == 2:
                    options += ["retrace both legs to get home", "undo both moves",
                                "fly both legs back in reverse order"]
        else:
            n = len(retrace.moves)
            what = "move" if n == 1 else f"{self.number(n)} moves"
            options = [f"retrace the last {what}", f"undo the last {what}, newest first",
                       f"fly the last {what} in reverse", f"go back the way you came over the last {what}"]
        text, tid = self._t(list(enumerate(options)))
        return text, f"retr.{int(retrace.everything)}.{tid}"

    def c_bearing(self, move: Bearing) -> tuple[str, str]:
        """"fly north-east 10 m", "move diagonally forward and to the left, 8 m, at 45 degrees"."""
        if move.frame == "world":
            name = COMPASS_POINTS[float(move.bearing)]
            if self._terse_step():
                return f"{name} {self.bare_number(move.distance)}", "tbe"
            d = self.length(move.distance)
            return self._t([(f"bew{i}", t) for i, t in enumerate((
                f"fly {name} {d}", f"fly {d} {name}", f"head {name} for {d}", f"go {d} to the {name}",
                f"move diagonally {name}, {d}", f"{d} {name}", f"travel {d} due {name}"))])
        short, long = BODY_DIAGONALS[move.bearing]
        d = self.length(move.distance)
        return self._t([(f"beb{i}", t) for i, t in enumerate((
            f"fly {d} diagonally {long}", f"move diagonally {long}, {d}, at 45 degrees between the two",
            f"go {short} at 45° for {d}", f"fly {short} {d}", f"slide {d} diagonally {long}",
            f"head {d} {short}, halfway between the two directions"))])

    def c_altitude(self, altitude: Altitude) -> tuple[str, str]:
        up = altitude.climb
        if altitude.height is None:
            back = "back up" if up else "back down"
            verb = "climb" if up else "descend"
            return self._t([(f"altb{i}", t) for i, t in enumerate((
                f"{verb} back to the height you began at", "return to your starting altitude",
                f"go {back} to your original height", f"come {back} to the starting height",
                "get back to the altitude you started at", f"{verb} back to the height you started from",
                f"{'rise' if up else 'drop'} back to where you were vertically at the start"))])
        h = altitude.height
        if self._terse_step():
            n = self.bare_number(h)
            return self._t([(f"talt{i}", t) for i, t in enumerate(
                (f"climb to {n}", f"rise to {n}") if up else (f"descend to {n}", f"drop to {n}"))])
        d = self.length(h)
        neutral = [f"go to an altitude of {d}", f"change altitude to {d}", f"level off at {d}",
                   f"fly to a height of {d} above the ground", f"move to {d} altitude"]
        if up:
            options = [f"climb to {d}", f"rise to {d}", f"go up to an altitude of {d}",
                       f"take the drone up to {d} above the ground", f"ascend to a height of {d}",
                       f"gain height until you are {d} up", f"climb until you are {d} above home"]
        else:
            options = [f"descend to {d}", f"drop to {d} altitude", f"come down to {d} above the ground",
                       f"bring it down to an altitude of {d}", f"sink to a height of {d}",
                       f"lower the drone to {d}", f"descend until you are {d} above home"]
        text, tid = self._t(list(enumerate(options + neutral)))
        return text, f"alt{tid}"

    def clause_of(self, step: Step, ctx: tuple[tuple[Step, ...], int] | None) -> tuple[str, str]:
        steps, index = ctx if ctx else ((), 0)
        previous = steps[index - 1] if ctx and index else None
        if isinstance(step, TakeOff):
            return self._t([("to0", "take off"), ("to1", "lift off"), ("to2", "get airborne"), ("to3", "launch")])
        if isinstance(step, Land):
            return self._t([("l0", "land"), ("l1", "touch down"), ("l2", "land the drone"), ("l3", "set down"),
                            ("l4", "bring it down and land")])
        if isinstance(step, Turn):
            yaw = wrap(heading_after(steps[:index])) if ctx and self.revision >= 3 else None
            return self.c_turn(step, yaw, previous)
        if isinstance(step, Move):
            return self.c_move(step)
        if isinstance(step, Offset):
            return self.c_offset(step)
        if isinstance(step, Shape):
            return self.c_shape(step, previous)
        if isinstance(step, Repeat):
            return self.c_repeat(step, previous)
        if isinstance(step, Again):
            return self.c_again(step, steps)
        if isinstance(step, Return):
            return self.c_return(step, steps, index)
        if isinstance(step, Retrace):
            return self.c_retrace(step)
        if isinstance(step, Altitude):
            return self.c_altitude(step)
        if isinstance(step, Bearing):
            return self.c_bearing(step)
        raise TypeError(step)

    # joining -----------------------------------------------------------------------------------
    def _chain(self, clauses: list[str], numbered: bool = True) -> tuple[str, str]:
        """Clauses in flight order, as one text (no final full stop). Joins by bare commas or "and"
        only where no clause holds a comma or an "and" of its own."""
        n = len(clauses)
        plain = not any("," in c or " and " in c or ":" in c for c in clauses)
        if n == 1:
            return clauses[0], "one"
        if self._terse and plain:
            return self._t([("tc0", ", ".join(clauses)), ("tc1", ". ".join(capitalise(c) for c in clauses))])
        if n == 2:
            a, b = clauses
            return self._t([("2a", f"{a}, then {b}"), ("2b", f"{a} and then {b}"), ("2c", f"{a}. Then {b}"),
                            ("2d", f"{a}. After that, {b}"), ("2e", f"first {a}, then {b}"), ("2f", f"{a}, and next {b}"),
                            ("2g", f"{a}; then {b}"), ("2h", f"{a}, followed by: {b}")]
                           + ([("2i", f"{a} and {b}")] if plain else []))
        styles = [0, 1, 3, 7] + ([4, 5] if numbered else []) + ([2, 6] if plain else [])
        style = self.pick(styles)
        if style == 0:
            middle = [f"{self.pick(('then', 'next,', 'after that,', 'then'))} {c}" for c in clauses[1:-1]]
            text = ". ".join([f"first, {clauses[0]}"] + middle + [f"finally, {clauses[-1]}"])
        elif style == 1:
            text = ", then ".join(clauses[:-1]) + f", and finally {clauses[-1]}"
        elif style == 2:
            text = ", ".join(clauses[:-1]) + f", and then {clauses[-1]}"
        elif style == 3:
            text = "; ".join(clauses[:-1]) + f"; then {clauses[-1]}"
        elif style == 4:
            text = " ".join(f"{i + 1}) {c}" for i, c in enumerate(clauses))
        elif style == 5:
            text = ". ".join(f"step {i + 1}: {c}" for i, c in enumerate(clauses))
        elif style == 6:
            text = ", ".join(clauses[:-1]) + f" and {clauses[-1]}"
        else:
            text = ". ".join(capitalise(c) for c in clauses[:-1]) + f". Finally, {clauses[-1]}"
        return text, f"n{style}"

    def _ordered(self, clauses: list[str], reorder_ok: bool) -> tuple[str, str, bool]:
        """Text, ordering form id, and whether the text order differs from the flight order."""
        n = len(clauses)
        if reorder_ok and n >= 2 and self.chance(0.3):
            style = self.rng.randrange(5)
            if style == 0:  # the first step said last
                rest, rid = self._chain(clauses[1:], numbered=False)
                lead = self.pick(("But first", "Before any of that", "Before all that", "Before you start"))
                return f"{rest}. {lead}, {clauses[0]}", f"first-last.{rid}", True
            if style == 1:  # the last step said first
                rest, rid = self._chain(clauses[:-1], numbered=False)
                lead = self.pick(("As your last move", "As the final step", "At the very end", "Last of all"))
                tail = self.pick(("Before that", "Up to then", "Before doing so"))
                return f"{lead}, {clauses[-1]}. {tail}: {rest}", f"last-first.{rid}", True
            marks = ",:;" if self.revision >= 3 else ",:"  # a ";" holds a repeat's count that must stay with its group
            pairs = [i for i in range(n - 1) if not any(ch in clauses[i] + clauses[i + 1] for ch in marks)]
            if not pairs:
                rest, rid = self._chain(clauses[1:], numbered=False)
                return f"{rest}. But first, {clauses[0]}", f"first-last.{rid}", True
            i = self.pick(pairs)
            a, b = clauses[i], clauses[i + 1]
            gerund_a = self._gerund(a)
            if style == 2 or not gerund_a:  # "B. Before that, A."
                pair = f"{b}. {self.pick(('Before that', 'Just before that', 'Prior to that'))}, {a}"
                form = "before-that"
            elif style == 3:
                pair = f"{b} after {gerund_a}"
                form = "after"
            else:
                pair = f"{b}, but only after {gerund_a}"
                form = "only-after"
            head = clauses[:i]
            tail = clauses[i + 2:]
            text = pair
            if head:
                text = "; then ".join(head) + f". Then {text}"
            if tail:
                text = text + f". {self.pick(('After that', 'Then', 'Next', 'Once done'))}, " + "; then ".join(tail)
            return text, f"{form}.{int(bool(head))}{int(bool(tail))}", True
        if reorder_ok and self.revision >= 2 and n >= 2 and self.chance(0.12):
            gerund_b = self._gerund(clauses[1])
            if n == 2 and gerund_b and "," not in clauses[1]:
                lead = self.pick(("before", "prior to"))
                return f"{lead} {gerund_b}, {clauses[0]}", "lead-before", True
            first, last = self._gerund(clauses[0]), self._gerund(clauses[-1])
            if n >= 3 and first and last and not any(ch in c for c in clauses for ch in ",:;"):
                middle = ", then ".join(clauses[1:-1])
                return f"start by {first}, end by {last}, and in between {middle}", "start-end", True
        if n >= 2 and self.chance(0.12):
            gerund_b = self._gerund(clauses[1])
            if gerund_b and n == 2 and "," not in clauses[1]:
                return f"{clauses[0]} before {gerund_b}", "before-ing", False
            if (gerund_b := self._gerund(clauses[0])) and "," not in clauses[0]:
                rest, rid = self._chain(clauses[1:], numbered=False)
                return f"after {gerund_b}, {rest}", f"after-ing.{rid}", False
        text, rid = self._chain(clauses)
        return text, rid, False

    def _heading_words(self, turn: Turn) -> str:
        return f"heading {turn.to:g}" if turn.as_heading_number else COMPASS_POINTS[turn.to]

    def _merged(self, steps: tuple[Step, ...], clauses: list[str], ids: list[str]) -> tuple[str, bool]:
        """Revision 3 says one pair of neighbouring steps as one clause, in place: a heading as the
        condition of the move after it ("strafe right 5 m once you are facing west"), or two moves
        under one verb ("fly right 7 m and east 7 m", flown one after the other). Returns the form
        id ("" where none) and whether the text then says them out of flight order."""
        if self.revision < 3 or not self.chance(0.2):
            return "", False
        plain = [not any(ch in c for ch in ",:;") for c in clauses]
        conditions = [i for i in range(len(steps) - 1) if isinstance(steps[i], Turn) and steps[i].to is not None
                      and not steps[i].back and isinstance(steps[i + 1], (*STRAIGHT_MOVES, Altitude)) and plain[i + 1]]
        pairs = [i for i in range(len(steps) - 1) if all(
            isinstance(s, Move) and s.angle is None and s.direction not in ("up", "down")
            and (s.frame == "body" or s.compass_words) for s in steps[i:i + 2])
            and (steps[i].frame, steps[i].direction) != (steps[i + 1].frame, steps[i + 1].direction)]
        if conditions and (not pairs or self.chance(0.5)):
            i = self.pick(conditions)
            where, move = self._heading_words(steps[i]), clauses[i + 1]
            number = steps[i].as_heading_number  # "on heading 270", never "facing heading 270"
            facing, pointing = ("on", "on") if number else ("facing", "pointing")
            options = [(f"{move} once you are {facing} {where}", True), (f"once you're {pointing} {where}, {move}", False),
                       (f"with the nose {pointing} {where}, {move}", False)]
            k = self.rng.randrange(len(options))
            clauses[i:i + 2] = [options[k][0]]
            ids[i:i + 2] = [f"cond{k}({ids[i]}+{ids[i + 1]})"]
            return f"cond{k}", options[k][1]
        if pairs:
            i = self.pick(pairs)
            words = []
            for move in steps[i:i + 2]:
                w = self.pick(COMPASS_WORDS[COMPASS[move.direction]][:2]) if move.frame == "world" \
                    else self.pick(AXIS_WORDS[move.direction])
                words.append(f"{w} {self.length(move.distance)}")
            verb = self.pick(("fly", "go", "move"))
            # a bare "and" only across frames: "go 3 m north and 2 m east" is the simultaneous move's wording
            k = self.rng.randrange(2) if steps[i].frame != steps[i + 1].frame else 1
            clauses[i:i + 2] = [f"{verb} {words[0]} and {words[1]}" if k == 0 else f"{verb} {words[0]} and then {words[1]}"]
            ids[i:i + 2] = [f"verb{k}({ids[i]}+{ids[i + 1]})"]
            return f"verb{k}", False
        return "", False

    def _spoken(self, steps: tuple[Step, ...], clauses: list[str]) -> tuple[str, str, bool] | None:
        """Revision 3's orderings that need the steps themselves, or None: a final heading said
        first ("ending at heading 270, first ..."), a spoken correction ("..., then A. No wait, A
        first"), three steps each said before the one after it ("C. Before doing so, B. Prior to
        both, A"), a count of the steps ahead of them ("Eight steps: ..."), a no-op lead ("hold
        position for a moment, then ...")."""
        if self.revision < 3 or not self.chance(0.25):
            return None
        n = len(clauses)
        plain = not any(ch in c for c in clauses for ch in ",:;")
        last = steps[-1] if len(steps) == n else None
        style = self.rng.randrange(5)
        if style == 0 and isinstance(last, Turn) and last.to is not None and not last.back and n >= 3:
            rest, rid = ", then ".join(clauses[:-1]) if plain else "; then ".join(clauses[:-1]), "then"
            where = self._heading_words(last)
            lead = self.pick((f"ending at {where}" if last.as_heading_number else f"ending up facing {where}",
                              f"finishing {'on' if last.as_heading_number else 'facing'} {where}"))
            return f"{lead}, {rest}", f"end-first.{rid}", True
        if style == 1 and n == 2 and plain:
            a, b = clauses
            return self.pick((f"{b}, then {a}. No wait, {a} first, then {b}",
                              f"{b} and then {a}. Actually, make that {a} first")), "correction", True
        if style == 2 and n == 3 and plain:
            a, b, c = clauses
            gerunds = [self._gerund(x) for x in clauses]
            forms = [f"{c}. Before doing so, {b}. Prior to both, {a}",
                     f"{c}. Before that, {b}; and before both of those, {a}"]
            if all(gerunds):
                forms.append(f"{c} after {gerunds[1]}, which itself comes after {gerunds[0]}")
            return self.pick(forms), "before-both", True
        if style == 3 and n >= 3 and len(steps) == n and all(
                isinstance(s, (*STRAIGHT_MOVES, Turn, Altitude, TakeOff, Land)) for s in steps):
            text, rid = self._chain(clauses)
            return f"{self.number(n)} steps: {text}", f"count.{rid}", False
        if style == 4:
            text, rid = self._chain(clauses, numbered=False)
            text = text.removeprefix("first, ")
            text = text[:1].lower() + text[1:]
            leads = ("wait a moment",) if isinstance(steps[0], TakeOff) else \
                ("hold position for a moment", "hover for a moment first", "wait a moment")
            return f"{self.pick(leads)}, then {text}", f"hold.{rid}", False
        return None

    def compose(self, spec: TaskSpec) -> tuple[str, str, tuple[str, ...]]:
        self._terse = bool(self.terse_share) and self.chance(self.terse_share)
        clauses, ids = [], []
        for index, step in enumerate(spec.steps):
            text, tid = self.clause_of(step, (spec.steps, index))
            clauses.append(text)
            ids.append(tid)
        refers = any(isinstance(s, (Return, Retrace, Again)) or (isinstance(s, Repeat) and s.wording == "again")
                     or (isinstance(s, Turn) and s.back) or (isinstance(s, Altitude) and s.height is None)
                     for s in spec.steps)
        # from revision 4, no two steps said as one where a later step refers back by position ("step
        # 5" would count the flown steps while the text then numbers one fewer)
        merged, merged_out_of_order = ("", False) if refers and self.revision >= 4 else \
            self._merged(spec.steps, clauses, ids)
        spoken = None if refers or merged else self._spoken(spec.steps, clauses)
        if spoken:
            text, order, reordered = spoken
        else:
            text, order, reordered = self._ordered(clauses, not refers)
        reordered = reordered or merged_out_of_order
        if merged:
            order = f"{merged}.{order}"
        lead, end, wid = self.pick(WRAPPERS)
        if (lead or end) and ("." in text or text[:1].isdigit() or text.startswith("step ")
                              or order.startswith(("end-first", "count"))):
            lead, end, wid = "", "", "plain"
        text = capitalise(lead + text) + (end if end else ".")
        text = text.replace("..", ".").replace(". ?", "?")
        text = ". ".join(capitalise(part) for part in text.split(". "))
        tags = ("clause-order",) if reordered else ()
        return text, f"{wid}/{order}/" + "+".join(ids), tags

    def instruction(self, spec: TaskSpec) -> tuple[str, str, tuple[str, ...]]:
        return self.compose(spec)

    def scenario(self, spec: TaskSpec) -> tuple[str, str, tuple[str, ...]]:
        site, thing = self.pick(SITES)
        body, form, tags = self.compose(spec)
        tone = self.rng.randrange(4)
        opener = self.pick(OPENERS).format(site=site)
        if tone == 0:
            text = f"{opener} {body}"
        elif tone == 1:
            text = f"{opener} {body} {self.pick(CLOSERS).format(thing=thing)}".strip()
        elif tone == 2:
            text = f"Please help with {site}. {body}"
        else:
            text = f"{body} This is for {site}, {self.pick(('so be careful', 'so fly carefully', 'keep it tidy'))}."
        return text, f"scenario{tone}/{form}", tags


def wrap(bearing: float) -> float:
    return float(round(bearing % 360.0, 6) % 360.0)
