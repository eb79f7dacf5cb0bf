"""Natural-language realisation of task specs: plain instructions and real-world scenarios (F3).

Every choice comes from the seeded ``random.Random`` passed in, so a seed gives the same text.
Wording varies in verbs, synonyms, units ("m", "meters", "metres"), number words, clause order,
connectors, where the frame is stated, and relative versus absolute headings. Scenario rewrites add
a site, a tone and purposes, never an action, and always state the frame of every movement.
"""
from __future__ import annotations

import random
from dataclasses import replace

from .tasks import COMPASS, Land, Move, Square, Step, TakeOff, TaskSpec, Turn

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
SAME_RULE_AGAIN = (" with the same heading behaviour as the first", ", keeping the same orientation rule as before",
                   " in the same manner as the first square", " to examine the same area in the same way")
SQUARE_PURPOSES = ("to cover the whole area", "to scan around {thing}", "to survey the section",
                   "to inspect the perimeter")


def capitalise(text: str) -> str:
    return text[:1].upper() + text[1:]


class Realiser:
    def __init__(self, rng: random.Random):
        self.rng = rng

    def pick(self, options):
        return self.rng.choice(options)

    def chance(self, p: float) -> bool:
        return self.rng.random() < p

    # numbers and units -------------------------------------------------------------------
    def number(self, n: int | float) -> str:
        n = int(n)
        return NUMBER_WORDS[n] if n in NUMBER_WORDS and self.chance(0.25) else str(n)

    def length(self, n: int) -> str:
        unit = self.pick(("meters", "meters", "metres", "m", "m"))
        if n == 1:
            unit = {"meters": "meter", "metres": "metre"}.get(unit, unit)
        return f"{n} m" if unit == "m" else f"{self.number(n)} {unit}"

    def length_adjective(self, n: int) -> str:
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
                if step.relation == "figure-8":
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
