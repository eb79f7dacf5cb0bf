"""Instruction–plan consistency: does the dry-run plan fly what the instruction states explicitly?

No model is involved. ``check(instruction, plan)`` reads these statements from the text:

* distances with a unit, in digits or words ("12 m", "five metres", "2.5 meters", "one and a half
  metres", "a four-metre box"), and a bare number right after a direction word ("forward eight");
* relative turns: a turn verb with an angle ("turn right 90", "rotate 45 degrees", "yaw left
  four-five"), "turn around", "a quarter turn", "a half turn", "an eighth of a turn", "30 degrees
  further clockwise", a step that is only "do a 180"; and the side of a step's one turn (right or
  clockwise, left or anticlockwise), bar a half turn and a heading ("turn left onto 270");
* slopes: "30 degrees below the horizontal", "an angle of 30 degrees from the horizontal axis";
* absolute headings: "face east", "the nose points south-west", "heading 090", "bearing 300";
  facing back: "point your nose back toward where you came from", "face the way you came"; and
  coming back to the first heading: "turn back to your original heading", "the heading you started
  with";
* absolute heights: "climb to 15 m", "bring it down to 4 m", "level off at 20 m", "an altitude of
  6 m", "altitude to 12 m", "18 m altitude", "until you are 12 m up", and in the terse register
  "climb to 18";
* shapes with a side: "a 5 m square", "a triangle with 7 m sides", "a hexagon with 6 m sides", "four
  legs of 5 metres", "a 10 m by 5 m rectangle", "rectangle, 12 m long and 6 m wide", and at a
  sentence's start "square, side 4 m" or "square, 5 m, ..."; how often a shape of a side is flown
  ("two 5 m squares", "three laps of a 3 m square") and, where the text names one shape, "twice
  round", "two laps of the square", "repeat that square", "fly it again" (never where shapes share
  a side); one shape flown once "nose first" or "tail first"; the legs of squares of one side in
  world terms, as a list of compass legs ("north, east, south, west", eight for two squares,
  "north-east-south-west") or a first leg and a way round ("clockwise from north", "starting east
  and turning left", "first leg south, anticlockwise");
* joint moves: "forward 5 m and up 5 m together", "10 m forward and 3 m up simultaneously", "at
  once", "in one go" tie the distances of their clause into one move;
* repetitions: "three times", "twice", "twice more", "again", "repeat", "five 2-metre climbs";
* the number of steps, in instructions that have no shape, repetition or return in them;
* returns to the start: "return to the start point", "come home", "back to where you started";
  and retraces: "undo those three moves", "reverse all three moves", "by reversing those moves",
  "fly back along those two horizontal legs", "the same route in reverse";
* directions of stated distances, in a step with one distance and one direction word ("8 m west",
  "climb 4 m", "strafe right 5 m", "a 5 m sidestep right", a bare "back 3 m") and nothing that bends
  it (a shape, a slope, a turn, a diagonal);
* the order of clauses: "X before you Y", "before Y, X", "X after Y", "after Y, X", "X once you Y",
  "Before that / Prior to both / Ahead of that, X", "after that X", "X, but first Y", "Y beforehand",
  "having first Y", "finally X", "as the final step", "your closing move is", "start by", "your
  opening move is", "First X. Next ..."; only where the text neither corrects itself ("no wait",
  "actually"), flies steps together ("while", "at once"), repeats ("again", "each"), returns ("the
  way you came", "back to"), names a shape nor a curve.

It finds a statement accounted for when the plan has, respectively: a move whose length, horizontal
length, or world or body component is that distance (a bare number may also be a turn); a turn of
that size either way, and to the stated side where one is; a move at that slope; a pose at that
heading or height (the start counts), and for facing back, a heading after some horizontal move
back along it or toward the start; for the first heading, a pose at it again after the plan first
turns away from it; as many moves of the side's length as the shape has legs, times
its laps (where it is flown more than once, a move of two sides counts twice: a figure-8's middle),
nose first each at its leg's bearing, tail first at the reverse; each square's legs whose
bearings it reads, a side long at those bearings, in the text's order with other moves allowed
between them (two collinear legs in a row may be one move); one move whose parts along
distinct axes are the joint distances; as many moves or turns of that size as the count; a pose
back over the start after the plan has left it; for a retrace, the moves stated before it (the last
as many as it says, or all) flown back right after them, each reversed, newest first; a move whose
component along the stated direction is that distance (a compass point or up/down along the world
axis; forward, backward, left, right along the body axis of the heading before the move, or along
the world axis too where the sentence names the world frame); for two ordered clauses, a move,
turn, or arrival at a heading or height of the earlier clause no later than the last of the later
one's (so a plan that flies the later clause first, and only then the earlier one, is a finding).

Outside shapes named with a size, curves ("radius", "loop", "orbit", "arc") and reordered text
("before", "after", "first"), a distance stated twice needs two moves (or one of twice the length),
and a turn stated twice two turns of that size;
without shapes, repetitions or returns, the plan has no more moves than stated distances (those a
joint phrase ties counting as one) and no more turns than stated turns. Where every distance is
stated as a step's one distance along one direction word, in two steps or more, with no bare
number, height, slope or number it cannot read, and no word outside a return to the start says a
move may span two axes (a joint phrase or any of ``_SPANNING``'s: a diagonal or a compass point
between two, a slope or an angle, a curve, a shape, a retrace, a place, point, height or altitude
to go to, "while", "straight", "across", "smoothly"), each move but a return to the start is along
one axis, world or body ("fly 6 m east, then climb 3 m" is two moves).

It never claims more than it can see. A number it cannot tie to a statement ("10 by 5 metres", "three
climbs in all"), a repetition whose antecedent may be a shape ("fly the same box again"), or an
instruction it cannot read gives no finding. It checks directions only where a step ties one distance
to one direction word, and order only between clauses an order word ties together.
"""
from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass, field
from typing import Iterable

from .contract import GROUND_Z_M, MOVE_EPSILON_M, TURN_EPSILON_DEG, transition, wrap_delta

Pose = tuple[float, float, float, float]

DISTANCE_TOLERANCE_M = 0.15
DISTANCE_TOLERANCE_FRACTION = 0.03
TURN_TOLERANCE_DEG = 2.0
SLOPE_TOLERANCE_DEG = 2.0
HEADING_TOLERANCE_DEG = 3.0
FACING_TOLERANCE_DEG = 5.0  # a leg flown nose first: its heading against the leg's bearing
HEIGHT_TOLERANCE_M = 0.3
HOME_TOLERANCE_M = 0.5  # the strict scoring rule's position tolerance

_DIGITS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
           "eight": 8, "nine": 9, "niner": 9}
_TEENS = {"ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13, "fourteen": 14, "fifteen": 15,
          "sixteen": 16, "seventeen": 17, "eighteen": 18, "nineteen": 19}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70,
         "eighty": 80, "ninety": 90}
_COUNTS = {"twice": 2, "thrice": 3}
_COMPASS = {"north": 0.0, "north-east": 45.0, "east": 90.0, "south-east": 135.0, "south": 180.0,
            "south-west": 225.0, "west": 270.0, "north-west": 315.0}

# At most six digits each side of the point: a longer number is not a distance anyone states.
_NUM = r"(?<![\d.])\d{1,6}(?:\.\d{1,6})?(?!\.?\d)"
_DIST = rf"({_NUM}) m\b"
_POINT = (r"(north[- ]?east|north[- ]?west|south[- ]?east|south[- ]?west|north|south|east|west)"
          # "east-west line", "the east fence": a compass word naming a thing, not a heading.
          r"(?![- ](?:north|south|east|west)\b|[- ]?(?:fence|wall|side|edge|line|axis|corner|bank|"
          r"face|end|row|gate|field|boundary|leg|lane|panel|window|door)\b)")
# "rotated 90 degrees relative to the travel", "a square rotated by 45 degrees" describe, not command.
# Verbs that go to a height when followed by "to" ("climb to 15 m", "bring it down to 4 m"), and
# what after the number says it is not one ("climb to 20 m/s", "drop to 4 m below").
_HEIGHT_VERB = (r"\b(?:climb|climbs|climbing|rise|rises|rising|ascend|ascends|ascending|descend|descends|descending"
                r"|drop|drops|dropping|lower|lowers|sink|sinks|sinking|(?:go|goes|come|comes) (?:up|down)"
                r"|(?:bring|take) (?:it|the drone) (?:up|down))")
_NOT_A_HEIGHT = r"(?!\s*(?:/|per\b|below\b|more\b|higher\b|lower\b))"
_TURN_VERB = r"\b(?:turn|turns|turning|rotate|rotates|rotating|yaw|yaws|yawing|pan|swing|sweep|spin)\b"
_DIRECTION = (r"\b(?:forward|forwards|ahead|back|backward|backwards|up|down|left|right|north|south|east|"
              r"west|climb|rise|descend|drop|advance|sink|lower)")
# "undo those three moves in reverse order", "reverse all three moves, last one first", "come back to
# the start by reversing those moves", "fly back along those two horizontal legs in reverse order",
# "the same route in reverse": the last moves (that many, or every one stated before) flown back.
_RETRACE = re.compile(r"\b(?:undo|undoing|reverse|reversing|retrace|retracing|back along)\s+(?:all\s+)?(?:of\s+)?"
                      r"(?:(?:those|these|the|your|its|my)\s+)?(?:last\s+)?(?:(?P<n>\d+)\s+)?(?P<horizontal>horizontal\s+)?"
                      r"(?:moves|legs|steps)\b"
                      r"|\b(?:the )?same (?:route|path|way)(?: back)? in reverse\b")
# "turn back to your original heading", "face your original direction", "swing back to the heading
# you started with", "end facing the way you started"; not "the opposite direction along the original
# heading".
_ORIGINAL_HEADING = re.compile(r"\b(?:to|face|facing|faces)\s+(?:your|the|its)\s+(?:original|initial|starting)\s+"
                               r"(?:heading|direction|orientation|yaw)\b|\bthe heading you started with\b"
                               r"|\bfacing the way you started\b")
# A square's course: a list of compass legs, or a first leg and a way round.
_COMPASS_CHAIN = re.compile(r"\b(?:north|south|east|west)(?:-(?:north|south|east|west))*\b")
_LEG_LIST_GAP = re.compile(r"[\s,()]*(?:(?:legs?|sides?|first|and|then)[\s,()]*)*")
_NOT_LEGS = re.compile(r"\b(?:face|facing|faces|look|looking|pointing|turn|turning|rotate|yaw|toward|towards"
                       r"|corners?|camera|aim|aiming|pan|panning|film|filming|photograph\w*)\b|\bpoint (?:the|your|it)\b")
# A list of compass points that names things ("the north, east, south and west faces") or moves of
# another length ("nudge 1 m north, east, south and west").
_NOT_LEGS_AFTER = re.compile(rf"\s*(?:{_DIST}|\d|each\b|(?:faces?|sides?|walls?|corners?|windows?|ends?|edges?"
                             rf"|fences?|facades?|points?)\b)")
_DISTANCE_BEFORE = re.compile(rf"{_DIST}\s*(?:to the |due )?$")
_BEARING_NAME = {bearing: name for name, bearing in _COMPASS.items()}
_LEG_POINT = (r"(north-east|north-west|south-east|south-west|(?:north|south|east|west)(?!-))(?:wards?)?\b"
              r"(?![- ](?:side|fence|wall|line|axis|edge|corner|end)|\s*\d| of\b)")
_FIRST_LEG = re.compile(
    rf"\b(?:clockwise|counter[- ]?clockwise|anti[- ]?clockwise|ccw|cw) (?:(?:starting|beginning) )?from (?:the )?{_LEG_POINT}"
    rf"|\b(?:first|opening|start|starting|initial) (?:leg|side)(?: (?:goes|going|runs|running|heading|is|pointing))?"
    rf"(?: (?:to(?:wards)?|due))?(?: the)? {_LEG_POINT}"
    rf"|\b(?:beginning|starting) with (?:a|the) (?:leg|side) (?:to(?:wards)? |going )?(?:the )?{_LEG_POINT}"
    rf"|\bstart(?:s|ing)?(?: off)?(?: by (?:heading|going|flying))?(?: (?:to(?:wards)?|due))?(?: the)? {_LEG_POINT}"
    rf"|\b{_LEG_POINT}(?: (?:leg|side))?[- ]first\b"
    rf"|\btravell?ing {_LEG_POINT}")
_SQUARE_SENSE = re.compile(r"\b(counter[- ]?clockwise|anti[- ]?clockwise|ccw|clockwise|cw)\b"
                           r"|\bturn(?:s|ing)? (?:to the )?(left|right)\b(?!\s*(?:\d|to\b|onto\b|by\b|and face))"
                           r"|\b(left|right)(?:[- ]hand)? turns?\b")
# A square's side in words ``_shapes`` does not read: "8 m legs", "11 m a side", "sides of 7 m", "box, 6 m".
_SQUARE_SIDE = re.compile(rf"{_DIST} (?:sides?|legs?|a side|on a side|per side|each side)\b"
                          rf"|\b(?:sides?|legs?) (?:of |are |each |measuring )?{_DIST}"
                          rf"|\b(?:square|box)(?: (?:one|two|a|b|1|2))?[,:] {_DIST}")
_SQUARE_WORD = re.compile(r"\b(?:square|box)(?:e?s)?\b")
_OTHER_SHAPE = re.compile(r"\b(?:rectangle|triangle|pentagon|hexagon|octagon|polygon|zig-?zag|circle|diamond|star)s?\b"
                          r"|\b\d+-sided\b")
# Text that may fly its squares out of the order it names them in.
_COURSE_REORDERED = re.compile(r"\b(?:before|beforehand|prior|earlier|but first|after(?! (?:that|this|it|each|every)\b))\b")
_SHAPES = {"square": 4, "box": 4, "triangle": 3, "pentagon": 5, "hexagon": 6, "octagon": 8}
_R = math.sqrt(0.5)
# A direction word -> its frame and unit vector: "world" in NED (x north, y east, z down), "body" in
# (forward, right, down) of the heading before the move.
_HEADED = {"north": ("world", (1, 0, 0)), "south": ("world", (-1, 0, 0)), "east": ("world", (0, 1, 0)),
           "west": ("world", (0, -1, 0)), "north-east": ("world", (_R, _R, 0)), "north-west": ("world", (_R, -_R, 0)),
           "south-east": ("world", (-_R, _R, 0)), "south-west": ("world", (-_R, -_R, 0)),
           **{word: ("world", (0, 0, -1)) for word in ("up", "upward", "upwards", "climb", "rise", "ascend")},
           **{word: ("world", (0, 0, 1)) for word in ("down", "downward", "downwards", "descend", "drop", "sink")},
           **{word: ("body", (1, 0, 0)) for word in ("forward", "forwards", "ahead")},
           **{word: ("body", (-1, 0, 0)) for word in ("backward", "backwards")},
           "right": ("body", (0, 1, 0)), "left": ("body", (0, -1, 0))}
_VERTICAL = {word for word, (_, axis) in _HEADED.items() if axis[2]}
_HEADED_WORD = re.compile(r"\b(" + "|".join(sorted(_HEADED, key=len, reverse=True)) + r")\b")
# Body words in a sentence that names the world frame may mean its axes ("backwards 8 m in the global frame").
_WORLD_FRAME = re.compile(r"\b(?:world|global|compass|map|earth|absolute|fixed)\b")
# "return to the start point", "come home", "go straight back to where you started"; not "turn back to where
# you were pointing at the start" nor "back down to your starting height".
_RETURN_HOME = re.compile(r"\b(?:return|returning|back|beeline|retrace\w*|come|go|head|fly|get)\b"
                          r"(?:\s+(?!point|pointing|heading|facing|yaw|nose)[a-z']+){0,5}?\s+"
                          r"(?:(?:the|your) start(?:ing)? (?:point|position|spot|location)\b|(?:the|your) start\b"
                          r"(?! (?:height|altitude|heading|level))|home\b|where you (?:started|began|took off)\b)")
_SLANTED = re.compile(r"\b(?:horizon|horizontal|level|slope|angle|diagonal|plane|direction)\b")
# A slope's words; a joint phrase may still make a diagonal ("as a single diagonal climb") or a leg
# of a shape in a plane.
_SLOPED = re.compile(r"\b(?:horizon|horizontal|level|slope|angle)\b")
# Anything in a step that makes its distance something other than one axis of one move.
_BENT = re.compile(r"[#]|\b(?:square|box|rectangle|triangle|shape|zig|lap|loop|orbit|circle|circuit|figure"
                   r"|diagonal|slope|angle|deg|plane|direction|top|bottom|upper|turn|rotate|yaw|face|facing|heading"
                   r"|bearing|pattern|leg|sides?\b|corner|times|twice|thrice|again|repeat|return|retrac|revers|back\b"
                   r"|same|each|every|total|all|more|further|another|half|both|way|toward|towards|from|per|instead"
                   r"|not|n't|never)")
# Words after which "do it again" may refer to a whole shape, whose moves the text does not spell out.
_SHAPE_WORDS = re.compile(r"\b(?:square|box|rectangle|triangle|lap|pattern|loop|orbit|figure|circuit|"
                          r"shape|route|path|zig)")
# Words that may name one move twice: "go down 2 m after you've flown east 7 m, and fly east 7 m ...".
_ORDER_WORDS = re.compile(r"\b(?:before|beforehand|after|first|finally|lastly|last|prior|once|ahead of|in between"
                          r"|until|then the|start by|opening|closing)\b")
# Words that announce moves or turns the text does not state one by one.
_UNCOUNTED_WORDS = re.compile(
    r"\b(?:square|box|rectangle|triangle|shape|figure|zig|lap|pattern|loop|orbit|circuit|repeat|return"
    r"|retrac|revers|undo|start|began|begin|original|mirror|corner|leg|side|round)"
    r"|\b(?:again|times|twice|thrice|more|came|same|home|each|every|all|pair|(?<!at )once|both|until|keep|in turn)\b"
    r"|\bback\b(?!(?: up| off| away)? \d)")  # "back 5 m" is a move, "come back" a return
# "forward 5 and up 5 together", "10 m forward and 3 m up simultaneously": the distances of one move.
_JOINT = re.compile(r"\b(?:at once|at the same time|simultaneously|together"
                    r"|in one (?:[a-z]+ )?(?:go|move|motion|diagonal)|as one (?:[a-z]+ )?(?:move|motion|diagonal)"
                    r"|in a single (?:[a-z]+ )?(?:move|motion|diagonal))\b")
# What may let one move span two axes without the words above: a diagonal, a slope or an angle, a
# curve, a shape's legs, a return or a retrace, a place or a height to go to.
_SPANNING = re.compile(r"\bat \d[\d.]* deg|\d deg(?:\s+[a-z]+)?\s+(?:climb|descent|ascent|dive|rise|drop|up|down"
                       r"|upward|downward)|\b(?:diagonal|slant|slope|angle|horizon|horizontal|level|plane|incline"
                       r"|while|whilst|as you|straight|direct|directly|beeline|point|waypoint|position|place|spot"
                       r"|offset|relative|towards?|across|north-east|north-west|south-east|south-west"
                       r"|(?:forward|back)-(?:left|right)|home|start|began|came|return|retrac|revers|undo|back|same"
                       r"|circle|semicircle|spiral|orbit|star|heart|arc|curve|single|line|combined|one straight"
                       r"|one leg|smooth\w*|altitude|height|of here|(?:ne|nw|se|sw)\b)|\bto \d"
                       r"|\b(?:square|box|rectangle|triangle|pentagon|hexagon|octagon|shape|zig|lap|loop|figure|pattern"
                       r"|route|path|circuit|polygon|parallelogram|diamond|corner|leg|side)")
# A curved path's radius or a loop's length is not a move of its own.
_CURVED = re.compile(r"\b(?:radius|diameter|loop|orbit|circl\w*|semicircl\w*|arc|spiral|curve)")
# "point your nose back toward where you came from", "face the way you came": a heading back along a move.
_FACE_BACK = re.compile(r"\b(?:face|faces|facing|point|points|pointing|turn|turns|look|looks|nose)"
                        r"(?:\s+(?:your|its|the|nose|camera|back|round|around|to|face|itself|yourself|drone|again|it))"
                        r"{0,4}\s+(?:toward|towards|the direction|in the direction|the way|where|back)\b[^.;,]{0,20}?"
                        r"\byou(?:'ve)? (?:came|come|arrived|flew|flown)\b")
# A shape flown nose first or tail first; and words that give its legs another heading.
_NOSE_FIRST = re.compile(r"\bnose[- ]first\b|\bnose (?:leading|forward along|along each|into the direction of travel"
                         r"|pointing where)|\bfacing (?:the way you (?:travel|go|move|fly)|travel\b|the direction of "
                         r"(?:travel|motion)|along each|where you(?:'re| are) going|forward along)")
_TAIL_FIRST = re.compile(r"\btail[- ]first\b|\bfacing away from where you(?:'re| are) going\b")
_OTHER_FACING = re.compile(r"\b(?:into|inward|inwards|outward|outwards|out of|centre|center|hold|held|holding|keep"
                           r"|kept|fixed|without turning|constant|camera|perpendicular|sideways|throughout|reverse"
                           r"|mirror|second|other|both|two|pair|again|once more|another|next|repeat|same|twice"
                           r"|rotate|against|backward|backwards|middle|opposite|away from the|only"
                           r"|(?:leg|side) (?:nose|tail)[- ]first)\b")  # "the first leg nose first"
# The side a turn goes to: right and clockwise are positive yaw (NED), left and anticlockwise negative.
_SIDE = re.compile(r"\b(right(?! (?:after|before|away|now|then|there|here)\b)|left|clockwise"
                   r"|(?:anti|counter)[- ]?clockwise|cw|ccw)\b")
_TURN_WORDS = re.compile(r"\b(?:turn|rotate|yaw|face|facing|faces|point|points|pointing|pan|swing|sweep|spin"
                         r"|heading|bearing|look|nose|orient)")


@dataclass(frozen=True)
class Finding:
    kind: str  # distance, direction, return, turn, slope, heading, height, shape, joint, repetition, steps, order
    message: str

    def __str__(self) -> str:
        return self.message


@dataclass(frozen=True)
class _Motion:
    before: Pose
    after: Pose
    counted: bool = True  # take-off and landing are not what a stated number describes

    @property
    def delta(self) -> list[float]:
        return transition(self.before, self.after)

    @property
    def moves(self) -> bool:
        return math.hypot(*self.delta[:3]) > MOVE_EPSILON_M

    @property
    def turn(self) -> float:
        return abs(self.delta[3])

    @property
    def lengths(self) -> list[float]:
        """Length, horizontal length, world components (x, y, z) and body components (forward, right)."""
        dx, dy, dz, _ = self.delta
        yaw = math.radians(self.before[3])
        forward = dx * math.cos(yaw) + dy * math.sin(yaw)
        right = -dx * math.sin(yaw) + dy * math.cos(yaw)
        return [math.hypot(dx, dy, dz), math.hypot(dx, dy), abs(dx), abs(dy), abs(dz), abs(forward), abs(right)]

    @property
    def axes(self) -> tuple[list[float], list[float]]:
        """The move's parts along the world axes (x, y, z) and along the body axes (forward, right, z)."""
        lengths = self.lengths
        return lengths[2:5], lengths[5:] + [lengths[4]]

    def along(self, word: str, world_frame_named: bool) -> list[float]:
        """Signed components of the move along the direction ``word`` names: a body word along the body
        axis, and also along the world axis where the sentence names the world frame."""
        frame, (a, b, c) = _HEADED[word]
        dx, dy, dz, _ = self.delta
        world = a * dx + b * dy + c * dz
        if frame == "world":
            return [world]
        yaw = math.radians(self.before[3])
        forward, right = dx * math.cos(yaw) + dy * math.sin(yaw), -dx * math.sin(yaw) + dy * math.cos(yaw)
        return [a * forward + b * right + c * dz] + ([world] if world_frame_named else [])

    @property
    def slope(self) -> float:
        dx, dy, dz, _ = self.delta
        return math.degrees(math.atan2(abs(dz), math.hypot(dx, dy)))


@dataclass
class _Statements:
    """What one step of the instruction states."""
    distances: list[float] = field(default_factory=list)
    bare: list[float] = field(default_factory=list)  # a move length or a turn
    turns: list[float] = field(default_factory=list)
    slopes: list[float] = field(default_factory=list)
    headings: list[float] = field(default_factory=list)
    heights: list[float] = field(default_factory=list)
    directed: list[tuple[float, str]] = field(default_factory=list)  # (distance, direction word)
    unread_numbers: int = 0  # "three right": perhaps a move
    unread_angles: int = 0  # "then right 45 degrees": perhaps a turn
    sided: list[tuple[float, int]] = field(default_factory=list)  # (turn, +1 right / -1 left) of a one-turn step

    def counted(self) -> list[tuple[str, float]]:
        """The sizes a repetition multiplies, each once."""
        sizes = [("move", d) for d in self.distances] + [("turn", a) for a in self.turns]
        return sorted(set(sizes + [("move or turn", b) for b in self.bare]))


@dataclass(frozen=True)
class _Step:
    text: str
    said: _Statements


def check(instruction: str, plan) -> list[Finding]:
    """Findings where the plan (``preflight.Plan``) does not account for what the instruction states."""
    motions = [_Motion(c.before, c.after, c.name not in ("takeoff", "land")) for c in plan.calls if c.moved]
    poses = [plan.start.pose] + [c.after for c in plan.calls]
    return _check(instruction, motions, poses)


def check_actions(instruction: str, actions: Iterable[Iterable[float]],
                  start: Pose = (0.0, 0.0, -10.0, 0.0)) -> list[Finding]:
    """The same check on ``[dx, dy, dz, dyaw]`` transitions flown from ``start``."""
    motions, pose = [], tuple(start)
    for dx, dy, dz, dyaw in actions:
        after = (pose[0] + dx, pose[1] + dy, pose[2] + dz, (pose[3] + dyaw) % 360.0)
        motions.append(_Motion(pose, after))
        pose = after
    return _check(instruction, motions, [tuple(start)] + [m.after for m in motions])


def summary(findings: list[Finding]) -> str:
    if not findings:
        return "the plan accounts for everything the instruction states that the check can read"
    return f"{len(findings)} finding{'s' if len(findings) > 1 else ''}: " + "; ".join(map(str, findings))


def _check(instruction: str, motions: list[_Motion], poses: list[Pose]) -> list[Finding]:
    try:
        return _findings(instruction, motions, poses)
    except (ArithmeticError, ValueError):  # a statement it cannot compute is one it cannot read
        return []


def _findings(instruction: str, motions: list[_Motion], poses: list[Pose]) -> list[Finding]:
    text = _normalize(instruction)
    sentences = [[_Step(step, _read_step(step)) for step in _steps(sentence)] for sentence in _sentences(text)]
    steps = [step.said for sentence in sentences for step in sentence]
    moves = [m for m in motions if m.moves]
    turns = [m for m in motions if m.turn > TURN_EPSILON_DEG]
    findings: list[Finding] = []

    def lengths_flown() -> str:
        return ", ".join(f"{math.hypot(*m.delta[:3]):.3g} m" for m in moves) or "none"

    for said in steps:
        for d in said.distances:
            if not any(_fits_move(d, m) for m in moves):
                findings.append(Finding("distance", f"the instruction states {d:g} m, but no move in the plan is "
                                                    f"{d:g} m long or has a {d:g} m part (moves: {lengths_flown()})"))
        for b in said.bare:
            if not any(_fits_move(b, m) for m in moves) and not any(_fits_turn(b, m) for m in turns):
                findings.append(Finding("distance", f"the instruction states {b:g} (no unit), but the plan has "
                                                    f"no move of {b:g} m and no turn of {b:g} degrees"))
        for a in said.turns:
            if abs(wrap_delta(a)) > TURN_EPSILON_DEG and not any(_fits_turn(a, m) for m in turns):
                flown = ", ".join(f"{m.turn:.3g}" for m in turns) or "none"
                findings.append(Finding("turn", f"the instruction says to turn {a:g} degrees, but the plan never "
                                                f"turns by {abs(wrap_delta(a)):g} degrees (turns: {flown})"))
        for a, side in said.sided:
            if any(_fits_turn(a, m) for m in turns) and not any(
                    abs(wrap_delta(m.delta[3] - side * a)) <= TURN_TOLERANCE_DEG for m in turns):
                findings.append(Finding("turn", f"the instruction says to turn {a:g} degrees "
                                                f"{'right' if side > 0 else 'left'}, but the plan turns "
                                                f"{abs(wrap_delta(a)):g} degrees only the other way"))
        for s in said.slopes:
            if not any(abs(m.slope - s) <= SLOPE_TOLERANCE_DEG for m in moves):
                findings.append(Finding("slope", f"the instruction states a slope of {s:g} degrees, but no move "
                                                 f"in the plan climbs or descends at {s:g} degrees"))
        for h in said.headings:
            if not any(_at_heading(p, h) for p in poses):
                findings.append(Finding("heading", f"the instruction names heading {h:g} degrees, but the plan "
                                                   f"never faces it (it ends at {poses[-1][3]:.0f} degrees)"))
        for h in said.heights:
            if not any(_at_height(p, h) for p in poses):
                findings.append(Finding("height", f"the instruction says to be {h:g} m above home, but the plan "
                                                  f"never is (it ends at {GROUND_Z_M - poses[-1][2]:.3g} m)"))

    for sentence in sentences:
        words = " ".join(step.text for step in sentence)
        if _SLANTED.search(words.replace("vertical plane", "")):
            continue  # "climb 20 degrees above horizontal while flying 15 m west": the 15 m is not along west
        world_frame_named = bool(_WORLD_FRAME.search(words))
        for d, word in (directed for step in sentence for directed in step.said.directed):
            if not any(_close(d, component) for m in moves for component in m.along(word, world_frame_named)):
                findings.append(Finding("direction", f"the instruction says {d:g} m {word}, but no move in the plan "
                                                     f"goes {d:g} m {word} (moves: {lengths_flown()})"))

    shapes = _shapes(text)
    if not _ORDER_WORDS.search(text) and not _sized_shape(text, shapes) and not _CURVED.search(text):
        # Outside shapes named with a size, which the text may state again leg by leg, each stated
        # distance is its own move.
        sizes = [x for said in steps for x in said.distances + said.bare]
        named = [float(x) for x in re.findall(rf"\b(?:the|that|this|those|same) {_DIST}", text)]  # "the 10 m run"
        for d in sorted(set(sizes)):
            stated = sum(_close(d, x) for x in sizes) - sum(_close(d, x) for x in named)
            flown = sum(_parts(d, m) or 2 * _close(2 * d, m.lengths[0]) for m in moves) + \
                sum(_fits_turn(d, m) for m in turns)
            if 1 < stated > flown:
                findings.append(Finding("distance", f"the instruction states a distance of {d:g} {stated} times, "
                                                    f"but the plan has {flown} move{'s' if flown != 1 else ''} "
                                                    f"of {d:g} m"))
        angles = [a for said in steps for a in said.turns]  # and a turn stated several times, as many turns
        for a in sorted(set(angles)):
            stated = sum(abs(a - x) <= TURN_TOLERANCE_DEG for x in angles)
            flown = sum(_fits_turn(a, m) for m in turns)
            if 1 < stated > flown:
                findings.append(Finding("turn", f"the instruction states a turn of {a:g} degrees {stated} times, "
                                                f"but the plan has {flown} turn{'s' if flown != 1 else ''} of that size"))

    joint_groups = _joint_groups(text)
    for group in joint_groups:
        if not any(_spans(group, m) for m in moves):
            findings.append(Finding("joint", f"the instruction states {' and '.join(f'{d:g} m' for d in group)} as "
                                             f"one move, but no move in the plan has those parts together "
                                             f"(moves: {lengths_flown()})"))
    # Only where every stated distance is a step's one distance along one direction word, in two
    # steps or more, and nothing else is stated that a move could carry along.
    directed = [d for said in steps for d in said.directed]
    plain = len(directed) >= 2 and all(len(said.directed) == len(said.distances) and not
                                       (said.bare or said.heights or said.slopes or said.unread_numbers)
                                       for said in steps)
    # A return to the start may be one move along two axes ("..., then return to where you started").
    returns = bool(_RETURN_HOME.search(text))
    if plain and not _JOINT.search(text) and not _SPANNING.search(_RETURN_HOME.sub(" ", text)):
        for m in moves:
            if m.counted and _axes(m) > 1 and not (returns and math.dist(m.after[:2], poses[0][:2]) <= HOME_TOLERANCE_M):
                findings.append(Finding("joint", f"the plan flies a {m.lengths[0]:.3g} m move along {_axes(m)} "
                                                 f"axes at once, but the instruction states each move along one "
                                                 f"axis and nothing flown at once"))
                break

    findings += _face_back(text, motions, poses[0])

    if returns:
        away = [math.dist(p[:2], poses[0][:2]) > HOME_TOLERANCE_M for p in poses]
        left = away.index(True) if any(away) else None
        if left is not None and all(away[left:]):
            findings.append(Finding("return", f"the instruction says to return to the start, but the plan never "
                                              f"comes back over it (it ends {math.dist(poses[-1][:2], poses[0][:2]):.3g}"
                                              f" m away)"))

    names, sides = {shape for _, _, shape in shapes}, {side for side, _, _ in shapes}
    one_shape = len(names) == 1 and (len(sides) == 1 or names == {"rectangle"})
    for side, legs, shape in shapes:
        laps = _laps(text, side, one_shape)
        legs *= laps
        # where the shape is flown more than once, two collinear sides may be one move: a figure-8's
        # middle, where its squares' legs meet
        flown = sum(1 if any(_close(side, x) for x in m.lengths[:2]) else 2 * (laps > 1 and _close(2 * side, m.lengths[0]))
                    for m in moves)  # a leg is a move of that length, not one with a part of it
        if flown < legs:
            findings.append(Finding("shape", f"the instruction asks for a {shape} with {side:g} m sides, but the "
                                             f"plan has {flown} move{'s' if flown != 1 else ''} of {side:g} m, "
                                             f"fewer than its {legs} sides of that length"))

    findings += _course_findings(text, moves, shapes)
    findings += _retrace_findings(text, moves)
    if _ORIGINAL_HEADING.search(text) and not re.search(r"\bopposite\b", text):
        turned = [i for i, p in enumerate(poses) if not _at_heading(p, poses[0][3])]
        if turned and not any(_at_heading(p, poses[0][3]) for p in poses[turned[0]:]):
            findings.append(Finding("heading", f"the instruction says to come back to the heading it started at "
                                               f"({poses[0][3] % 360:.0f} degrees), but after turning away the plan "
                                               f"never faces it again (it ends at {poses[-1][3] % 360:.0f} degrees)"))

    # One shape, flown once, nose (or tail) first, and no distance stated but its sides and climbs or
    # descents: each leg is flown at its bearing (or the reverse).
    nose, tail = _NOSE_FIRST.search(text), _TAIL_FIRST.search(text)
    side_moves = [m for m in moves if any(_close(side, m.lengths[1]) for side in sides)]
    level = [d for said in steps for d in said.distances if d not in {x for x, word in said.directed if word in _VERTICAL}]
    if len(names) == 1 and bool(nose) != bool(tail) and not _OTHER_FACING.search(text) \
            and len(side_moves) == sum(n for _, n, _ in shapes) \
            and all(any(_close(d, side) for side in sides) for d in level):
        for m in side_moves:
            travel = math.degrees(math.atan2(m.delta[1], m.delta[0]))
            if abs(wrap_delta(m.before[3] - travel - (0.0 if nose else 180.0))) > FACING_TOLERANCE_DEG:
                findings.append(Finding("heading", f"the instruction says to fly the {next(iter(names))} "
                                                   f"{'nose' if nose else 'tail'} first, but the plan flies a leg "
                                                   f"towards {travel % 360:.0f} degrees at heading {m.before[3]:.0f}"))
                break

    for (kind, size), (times, phrase) in sorted(_repetitions(sentences).items()):
        flown = sum((kind != "turn" and _fits_move(size, m)) or (kind != "move" and _fits_turn(size, m))
                    for m in motions)
        if flown < times:
            unit = {"move": " m", "turn": " degrees", "move or turn": ""}[kind]
            findings.append(Finding("repetition", f"the instruction says '{phrase}' for {size:g}{unit}, so at "
                                                  f"least {times} {kind}s of that size, but the plan has {flown}"))

    if not _UNCOUNTED_WORDS.search(text) and not re.search(rf"\b\d+ {_NUM} m\b", text):
        stated = sum(len(s.distances) + len(s.bare) + len(s.heights) + s.unread_numbers for s in steps) - \
            sum(len(group) - 1 for group in joint_groups)  # the distances of a joint phrase are one move
        counted = [m for m in moves if m.counted]
        if stated and len(counted) > stated:
            findings.append(Finding("steps", f"the instruction states {stated} move{'s' if stated > 1 else ''} "
                                             f"and no repetition, but the plan has {len(counted)}"))
        # Each step asks for at most one turn per turn it states, or one if it only has a turn word.
        turn_words = sum(max(len(s.said.turns) + len(s.said.headings) + len(s.said.bare) + s.said.unread_angles,
                             len(_TURN_WORDS.findall(s.text)) > 0) for sentence in sentences for s in sentence)
        if len(turns) > turn_words:
            findings.append(Finding("steps", f"the instruction asks for at most {turn_words} turn"
                                             f"{'s' if turn_words != 1 else ''}, but the plan has {len(turns)}"))
    return findings + _order_findings(text, motions)


# The order check: the marks and words a sentence is cut at, kept to say how its clauses are ordered.
_ORDER_JOINS = re.compile(r"([,;:()]|\bthen\b|\band\b|\bbut\b|\bthough\b|\bbefore\b(?! anything| all else| everything)"
                          r"|\bafter\b|\bprior to\b"
                          r"|\bahead of\b|\bonce\b(?= (?:you|you've|you're|it|it's|the drone)\b))")
_LATER_JOINS = {"after", "once"}
_EARLIER_JOINS = {"before", "prior to", "ahead of"}
# "turn right 90, but only after flying 8 m south"; not "fly 5 m north, then after turning ... fly 3 m"
_ATTACHED_JOINS = {",", "but"} | _LATER_JOINS | _EARLIER_JOINS
# Where the text corrects itself, flies steps together, repeats or returns, or names a shape, the
# order of its clauses is not the order of its moves in a way the check can follow.
_UNORDERED = re.compile(r"\b(?:no wait|wait|scratch|actually|instead|correction|rather|i mean|sorry|make that"
                        r"|change of plan|second thought|while|whilst|as you\b|meanwhile|same|again|repeat|times"
                        r"|twice|thrice|each|every|return|retrac|revers|undo|came|home|start(?:ing)? point|back to"
                        r"|where you|original)")
_FILLER_CLAUSE = re.compile(r"(?:only|just|please|you (?:should|need to|must)"
                            r"|(?:in (?:the )?)?(?:body|world)(?: frame)?(?: throughout)?|world[- ]referenced"
                            r"|on the world grid)")
# "before that", "after it", "prior to both", "after which": the clause next to it in the text.
_ANAPHOR_LEAD = re.compile(r"(?:that|this|it|which|doing so|doing that|so|both(?: of (?:those|them|these))?"
                           r"|all (?:of )?(?:that|this|those|these|the above)|any of (?:that|this))\b(?!')"
                           r"(?!\s*(?:has|have|is|was|are|does|did|[a-z]+s|[a-z]+ed)\b)"  # "after it turns": a subject
                           r"\s*:?\s*")
# "before you climb 5 m", "after flying 8 m south", "once you are pointing west": a clause of its own.
_SUBORDINATE = re.compile(r"(?:only\s+)?(?:you|you've|you're|it|it's|the drone|[a-z]+ing)\b")
_OPENING = re.compile(r"(?:(?:and|but|so)\s+)?(?:to (?:start|begin)(?: with)?|start(?:ing)? (?:off )?(?:by|with)"
                      r"|begin(?:ning)? (?:by|with)|before anything else|open (?:the sequence |up )?(?:with|by)"
                      r"|(?:your|the) (?:opening|first) (?:move|step|action|thing)(?: to do| you do)? is)\b")
_BEFORE_THE_REST = re.compile(r".*(?<!nose )(?<!tail )(?<!nose-)(?<!tail-)\b(?:first|beforehand)$|.*\bhaving first\b")
_FIRST = re.compile(r"(?:(?:and|but|so)\s+)?(?:first(?:ly)?(?! (?:leg|side|move|lane|corner|one|square|box|time|point"
                    r"|row|step|panel))|first of all)\b|" + _OPENING.pattern + "|" + _BEFORE_THE_REST.pattern)
_CLOSING = re.compile(r"(?:(?:and|but|so)\s+)?(?:end (?:by|with)|finish (?:by|with)|as (?:your|the) (?:last|final"
                      r"|closing) (?:move|step|action|thing)|(?:your|the) (?:last|final|closing) (?:move|step|action"
                      r"|thing)(?: to do| you do)? is)\b"
                      r"|.*\b(?:as (?:your|the)|is (?:your|the)) (?:last|final|closing) (?:move|step|action)$")
# "Finally, ...", "to finish, ...": after what was said before it (a closing position, above: after the rest)
_LAST = re.compile(r"(?:(?:and|but|so)\s+)?(?:finally|lastly|last of all|at the (?:very )?end(?! of)"
                   r"|to (?:finish|end|wrap up|close)(?! up| of))\b|" + _CLOSING.pattern)
# A mark that is a clause of its own ("Finally, go up 4 m") is about the next clause.
_MARK_ALONE = re.compile(r"(?:and |but |so )?(?:first(?:ly)?|first of all|finally|lastly|last of all|before anything else"
                         r"|at the (?:very )?end|as (?:your|the) (?:last|final|closing) (?:move|step|action|thing)"
                         r"|to (?:start|begin|finish|end|wrap up|close)(?: with)?)")
# "ending at heading 270, first fly south 8 m": a state to be in, not a step in the order
_STATE_CLAUSE = re.compile(r"(?:ending|finishing|starting|beginning|keeping|holding|facing|pointing|staying)\b")


@dataclass(frozen=True)
class _Clause:
    text: str
    joins: frozenset[str]  # what comes between it and the clause before it in its sentence
    sentence: int
    opens: bool  # the first clause of its sentence
    world: bool  # its sentence names the world frame
    said: _Statements


def _order_findings(text: str, motions: list[_Motion]) -> list[Finding]:
    """Where the text orders two clauses with an order word and the plan flies the later one's
    moves or turns all before the earlier one's."""
    if _UNORDERED.search(text) or _JOINT.search(text) or _SHAPE_WORDS.search(text) or _CURVED.search(text):
        return []
    clauses = _clauses(text)
    findings = []
    for earlier, later in _ordered_pairs(clauses):
        done, then = _flown_at(earlier, motions), _flown_at(later, motions)
        if done and then and min(done) > max(then):
            findings.append(Finding("order", f"the instruction puts '{earlier.text}' before '{later.text}', but "
                                             f"the plan flies it after"))
    return findings


def _clauses(text: str) -> list[_Clause]:
    clauses = []
    for number, sentence in enumerate(_sentences(text)):
        world, joins, opens = bool(_WORLD_FRAME.search(sentence)), set(), True
        for index, part in enumerate(_ORDER_JOINS.split(sentence)):
            part = part.strip()
            if not part:
                continue
            if index % 2:  # a join the split kept
                joins.add(part)
            elif _FILLER_CLAUSE.fullmatch(part):
                continue  # "turn right 90, but only after ...": the joins carry on to the next clause
            else:
                clauses.append(_Clause(part, frozenset(joins), number, opens, world, _read_step(part)))
                joins, opens = set(), False
    return clauses


def _ordered_pairs(clauses: list[_Clause]) -> list[tuple[_Clause, _Clause]]:
    """(earlier, later) for each pair of clauses an order word puts in order."""
    pairs = []
    for i, clause in enumerate(clauses):
        previous = clauses[i - 1] if i > 0 else None
        following = clauses[i + 1] if i + 1 < len(clauses) else None
        later = bool(clause.joins & _LATER_JOINS)
        if not later and not clause.joins & _EARLIER_JOINS:
            continue
        lead = _ANAPHOR_LEAD.match(clause.text)
        if lead and previous is not None:
            rest = clause.text[lead.end():]
            if rest:  # "and after that rotate right 60 deg"
                event = _Clause(rest, clause.joins, clause.sentence, clause.opens, clause.world, _read_step(rest))
            elif following is not None and following.joins <= {",", ":"}:  # "Before doing so, fly forward 6 m"
                event = following
            else:
                continue
            pairs.append((previous, event) if later else (event, previous))
        elif _SUBORDINATE.match(clause.text):
            fronted = following is not None and not following.opens and following.joins == {","} and \
                (clause.opens or bool(clause.joins - _LATER_JOINS - _EARLIER_JOINS))
            if fronted:  # "After moving back 4 m, drop 3 m"
                pairs.append((clause, following) if later else (following, clause))
            elif previous is not None and not clause.opens and clause.joins <= _ATTACHED_JOINS \
                    and _statements(clause.said) == 1:  # "fly forward 10 m after you descend 2 m"
                pairs.append((clause, previous) if later else (previous, clause))
    lasts = [i for i, clause in enumerate(clauses) if _LAST.match(clause.text)]
    if len(lasts) == 1:  # "finally": after what came before; "your closing move is": also what its sentence does not add
        i = lasts[0]
        step = _marked_step(clauses, i)
        closing = bool(_CLOSING.match(clauses[i].text))
        pairs += [(clause, step) for j, clause in enumerate(clauses) if clause is not step and j != i
                  and not _STATE_CLAUSE.match(clause.text)
                  and (j < i or closing and (clause.sentence != step.sentence or clause.joins & {"but", "though"}))]
    firsts = [i for i, clause in enumerate(clauses) if _FIRST.match(clause.text)]
    if len(firsts) == 1:
        i = firsts[0]
        step = _marked_step(clauses, i)
        others = [clause for j, clause in enumerate(clauses) if clause is not step and j != i
                  and not _STATE_CLAUSE.match(clause.text)]
        if _OPENING.match(clauses[i].text) or not any(_statements(clause.said) for clause in clauses[:i]) and \
                not any(clause.joins & _EARLIER_JOINS for clause in clauses):
            # "Start by yawing 60 deg", "First face south. Next, 7 m ahead.": before the rest
            pairs += [(step, clause) for clause in others]
        elif step.joins & {"but", "though"} or _BEFORE_THE_REST.match(step.text):
            # "fly 10 m north, but first climb 3 m", "Climb 6 m. First, though, fly 3 m south."
            earlier = [clause for clause in others if clause.sentence == step.sentence and clauses.index(clause) < i]
            pairs += [(step, clause) for clause in earlier or
                      [clause for clause in others if clause.sentence == step.sentence - 1]]
    return pairs


def _statements(said: _Statements) -> int:
    return len(said.distances) + len(said.bare) + len(said.turns) + len(said.headings) + len(said.heights)


def _marked_step(clauses: list[_Clause], i: int) -> _Clause:
    """The clause an order mark is about: its own, or the next where the mark is a clause alone ("Finally, go up")."""
    return clauses[i + 1] if _MARK_ALONE.fullmatch(clauses[i].text) and i + 1 < len(clauses) else clauses[i]


def _flown_at(clause: _Clause, motions: list[_Motion]) -> set[int]:
    """The indices of the motions that fly what the clause states (-1: the start is at its heading or height)."""
    said, found = clause.said, set()
    undirected = list(said.distances)
    for d, _ in said.directed:
        undirected.remove(d)
    for i, m in enumerate(motions):
        if m.moves and (any(_close(d, x) for d, word in said.directed for x in m.along(word, clause.world))
                        or any(_fits_move(d, m) for d in undirected + said.bare)):
            found.add(i)
        if m.turn > TURN_EPSILON_DEG and any(_fits_turn(a, m) for a in said.turns + said.bare):
            found.add(i)
    states = [lambda p, h=h: _at_heading(p, h) for h in said.headings]
    states += [lambda p, h=h: _at_height(p, h) for h in said.heights]
    for holds in states:  # a heading or height is reached where a motion comes to it
        reached = {i for i, m in enumerate(motions) if holds(m.after) and not holds(m.before)}
        if reached and holds(motions[0].before):
            reached.add(-1)
        found |= reached  # none where the plan never leaves it: then it holds before and after anything
    return found


def _face_back(text: str, motions: list, start: Pose) -> list[Finding]:
    """A finding where the text says to face back the way it came and the plan never does, after
    some horizontal move, face back along it or toward the start (in either profile's frame: yaw is
    the bearing atan2(dy, dx) of the move (dx, dy))."""
    match = _FACE_BACK.search(text)
    if not match or not re.search(rf"{_NUM}", text[:match.start()]) or _faces_back(motions, start):
        return []  # "turn around to face the way you came, then fly 10 m": no move came before it
    return [Finding("heading", "the instruction says to face back the way it came, but the plan never faces back "
                               "along a move it has made, nor toward the start")]


def _faces_back(motions: list, start: Pose) -> bool:
    for k, m in enumerate(motions):
        dx, dy = m.delta[:2]
        if math.hypot(dx, dy) <= MOVE_EPSILON_M:
            continue
        bearings = [math.degrees(math.atan2(-dy, -dx))]
        if math.dist(m.after[:2], start[:2]) > MOVE_EPSILON_M:
            bearings.append(math.degrees(math.atan2(start[1] - m.after[1], start[0] - m.after[0])))
        if any(_at_heading(later.after, b) for later in motions[k:] for b in bearings):
            return True
    return False


def _joint_groups(text: str) -> list[list[float]]:
    """The distances that each joint phrase ties into one move: those of the clause it is in (up to a
    comma, a semicolon, a colon, "then", "before" or "after"), when there are two or three."""
    groups = []
    for sentence in _sentences(text):
        if _SLOPED.search(sentence):
            continue  # "15 m west at 20 deg above the horizontal": a slope's distances are not its axes
        for clause in re.split(r"[,;:]|\b(?:then|after|before)\b", sentence):
            if _JOINT.search(clause) and not re.search(r"\bdeg\b", clause):
                said = _read_step(clause)
                # "forward 5 and up 5 together": bare numbers after direction words, where nothing turns
                distances = said.distances + ([] if _TURN_WORDS.search(clause) else said.bare)
                if 2 <= len(distances) <= 3:
                    groups.append(distances)
    return groups


def _spans(group: list[float], m: _Motion) -> bool:
    """Whether one move's parts along distinct axes (world, body, or horizontal and vertical) are ``group``."""
    world, body = m.axes
    for axes in (world, body, [m.lengths[1], world[2]]):
        if len(axes) >= len(group) and any(all(_close(d, axes[i]) for d, i in zip(group, chosen))
                                           for chosen in itertools.permutations(range(len(axes)), len(group))):
            return True
    return False


def _axes(m: _Motion) -> int:
    """The fewest axes, world or body, that the move has a part along."""
    return min(sum(part > DISTANCE_TOLERANCE_M for part in axes) for axes in m.axes)


def _parts(d: float, m: _Motion) -> int:
    """How many stated distances of ``d`` one move can account for: one per matching axis ("3 m north and
    3 m east in one move"), or one for its length."""
    length, horizontal = m.lengths[:2]
    world, body = m.axes
    return max(sum(_close(d, x) for x in world), sum(_close(d, x) for x in body), int(_close(d, length)),
               int(_close(d, horizontal)))


def _fits_move(d: float, m: _Motion) -> bool:
    """A move whose length, horizontal length, or world or body component is ``d``."""
    return any(_close(d, length) for length in m.lengths)


def _fits_turn(angle: float, m: _Motion) -> bool:
    return abs(m.turn - abs(wrap_delta(angle))) <= TURN_TOLERANCE_DEG


def _at_heading(pose: Pose, heading: float) -> bool:
    return abs(wrap_delta(pose[3] - heading)) <= HEADING_TOLERANCE_DEG


def _at_height(pose: Pose, height: float) -> bool:
    return abs(GROUND_Z_M - pose[2] - height) <= HEIGHT_TOLERANCE_M


def _close(stated: float, flown: float) -> bool:
    return abs(stated - flown) <= max(DISTANCE_TOLERANCE_M, DISTANCE_TOLERANCE_FRACTION * stated)


def _normalize(instruction: str) -> str:
    """Lower case, numbers in digits, "m" for every metre and "deg" for every degree."""
    t = instruction.lower().replace("°", " degrees").replace("º", " degrees")
    t = re.sub("[\u2010-\u2015]", "-", t).replace("\u2019", "'")
    t = re.sub(r"(?:^|(?<=[\s:]))(?<!,\s)\d{1,2}\)\s", "; ", t)  # list numbers "1) climb 5 m 2) ...", not "(2, 1) "
    t = re.sub(r"\b(north|south) (east|west)\b", r"\1-\2", t)
    t = re.sub(r"\b(north|south)(east|west)\b", r"\1-\2", t)
    digit = "|".join(_DIGITS)
    # Radio style: "one-two metres" is 12, "zero-niner-zero" is 090.
    t = re.sub(rf"\b(?:{digit})(?:-(?:{digit}))+\b",
               lambda m: "".join(str(_DIGITS[w]) for w in m.group(0).split("-")), t)
    t = re.sub(r"\b(?:a|one) hundred\b", "100", t)
    t = re.sub(rf"\b({'|'.join(_TENS)})(?:[- ]({'|'.join(w for w in _DIGITS if w not in ('zero', 'niner'))}))?\b",
               lambda m: str(_TENS[m.group(1)] + (_DIGITS[m.group(2)] if m.group(2) else 0)), t)
    # "one" is a number only before a unit: "the right one", "in one go" are not.
    t = re.sub(r"\bone(?= (?:metres?|meters?|m|degrees?|and a half)\b)", "1", t)
    words = "|".join(w for w in {**_DIGITS, **_TEENS} if w != "one")
    t = re.sub(rf"\b({words})\b", lambda m: str({**_DIGITS, **_TEENS}[m.group(1)]), t)
    t = re.sub(r"\b100 (?:and )?(\d{1,2})\b(?![.\d])", lambda m: str(100 + int(m.group(1))), t)  # one hundred twenty
    t = re.sub(r"\ba (?:metres?|meters?) and a half\b", "1.5 m", t)
    t = re.sub(r"\bhalf a (?:metre|meter)\b", "0.5 m", t)
    t = re.sub(r"\b(\d+) and a half\b", lambda m: f"{int(m.group(1)) + 0.5:g}", t)
    t = re.sub(r"(\d)[\s-]*(?:metres|meters|metre|meter|m)\b", r"\1 m", t)
    return re.sub(r"(\d)[\s-]*degrees?\b", r"\1 deg", t)


def _sentences(text: str) -> list[str]:
    return [s for s in re.split(r"[.!?]+(?!\d)", text) if s.strip()]


def _steps(sentence: str) -> list[str]:
    """Clauses; a step that ends in a colon keeps it, for "three times: north 4 m, up 2 m"."""
    parts = re.split(r"(:)|[,;()/]|\bthen\b|\band\b|\bbut\b|\bbefore\b|\bafter\b|\bwhile\b", sentence)
    steps: list[str] = []
    for part in parts:
        if part == ":" and steps:
            steps[-1] += ":"
        elif part and part.strip():
            steps.append(part.strip())
    return steps


def _take(pattern: str, text: str, found: list[float], group: int = 1) -> str:
    """Append each match's number to ``found`` and blank the match out of ``text``."""
    for match in reversed(list(re.finditer(pattern, text))):
        found.insert(0, float(match.group(group)))
        text = text[:match.start()] + "#" * (match.end() - match.start()) + text[match.end():]
    return text


def _read_step(step: str) -> _Statements:
    said = _Statements()
    s = re.sub(rf"{_NUM} m for every {_NUM} m|every {_NUM} m", " ", step)  # a ratio, not a length
    s = re.sub(rf"\b(?:within|than|least|most|beyond) {_NUM} m", " ", s)  # a bound, not a move
    s = _take(rf"{_HEIGHT_VERB}\s+(?:(?:the drone|it|back|again)\s+)?to\s+"
              rf"(?:(?:a|an) (?:height|altitude) of\s+)?{_DIST}{_NOT_A_HEIGHT}", s, said.heights)
    s = _take(rf"\blevel(?:s|ling|led)? (?:off|out) at {_DIST}{_NOT_A_HEIGHT}", s, said.heights)
    s = _take(rf"\b(?:altitude|height) (?:of|to) {_DIST}", s, said.heights)
    s = _take(rf"{_DIST} (?:altitude|above (?:the )?(?:ground|home))", s, said.heights)
    s = _take(rf"\buntil (?:you are|it is|you're) {_DIST} (?:up|high)\b", s, said.heights)
    s = _take(rf"\b(?:climb|descend|rise|drop) to ({_NUM})\b(?! m| deg|\s*(?:times|more)\b)", s,
              said.heights)  # terse: "climb to 18"
    s = _take(rf"({_NUM}) deg(?: angle)?(?: (?:up|down|upward|downward))? (?:above|below|from|up from|down from)"
              r" (?:the )?(?:horizontal|horizon|level)", s, said.slopes)
    headings: list[float] = []
    s = _take(rf"\b(?:heading|bearing)\s+(?:of\s+|to\s+|round\s+to\s+)?({_NUM})\b(?! m)", s, headings)
    s = _take(rf"\b(?:face|faces|facing)\s+({_NUM}) deg", s, headings)
    s = _take(rf"{_TURN_VERB}\s+(?:[a-z]+\s+){{0,2}}?to\s+({_NUM}) deg", s, headings)
    said.headings += [h % 360.0 for h in headings]
    for pattern in (rf"(?<!\ba )(?<!\bthe )\b(?:face|faces|facing|faced|point|points|pointing|pointed|look|looking"
                    rf"|looks|nose)\s+(?:(?:toward|towards|to|at|on|due|the|local|its|nose|held|kept|fixed"
                    rf"|round|back|again|heading)\s+){{0,3}}{_POINT}",
                    rf"\b(?:to|on|holding|hold|held|keep|keeping)\s+(?:a\s+|the\s+)?heading\s+(?:of\s+)?{_POINT}",
                    rf"\bheading\s+(?:round\s+to|held|fixed|kept)\s+(?:on\s+)?{_POINT}",
                    rf"\b(?:swing|swings|bring|turn|turns|rotate|yaw)\s+(?:[a-z']+\s+){{0,3}}?(?:round|around|back)"
                    rf"\s+to\s+(?:the\s+)?{_POINT}"):
        for match in re.finditer(pattern, s):
            said.headings.append(_COMPASS[match.group(1).replace(" ", "-")])
        s = re.sub(pattern, lambda m: "#" * len(m.group(0)), s)
    s = _take(rf"{_TURN_VERB}((?:\s+(?!to\b|heading\b|bearing\b|track\b)[a-z']+){{0,4}}?)\s+({_NUM})\b(?! m)",
              s, said.turns, group=2)
    s = _take(rf"({_NUM}) deg (?:further|more) (?:clockwise|counter-clockwise|anti-?clockwise)", s, said.turns)
    s = _take(r"\b(?:do|make|pull|perform) an? (180|90)\s*$", s, said.turns)
    said.turns += [180.0] * len(re.findall(r"\bturn(?:ing|s)? (?:a)?round\b|\bhalf turn\b", s))
    said.turns += [90.0] * len(re.findall(r"\bquarter turn\b", s))
    said.turns += [45.0] * len(re.findall(r"\beighth of a turn\b", s))
    sides = {1 if side in ("right", "clockwise", "cw") else -1 for side in _SIDE.findall(step)}
    # a turn of 180 or more may go either way round (set_yaw takes the short way)
    if len(said.turns) == 1 and len(sides) == 1 and said.turns[0] < 180 - TURN_TOLERANCE_DEG \
            and not re.search(rf"\b(?:onto|to)\s+{_NUM}", step):  # "turn left onto 270" names a heading
        said.sided.append((said.turns[0], sides.pop()))
    distances = re.findall(_DIST, s)
    headed = _HEADED_WORD.findall(s)
    if len(distances) == 1 and len(headed) == 1 and not _BENT.search(s):
        said.directed.append((float(distances[0]), headed[0]))
    elif re.fullmatch(rf"back\s+{_DIST}", s.strip()):
        said.directed.append((float(distances[0]), "backward"))  # terse "back 3 m" is a move; "fly back 3 m" may return
    s = _take(_DIST, s, said.distances)
    s = _take(rf"{_DIRECTION}\s+(?:(?:off|up|down|over|by|another|more|further)\s+)?({_NUM})\b(?! m| deg)", s,
              said.bare)
    said.unread_angles = len(re.findall(rf"{_NUM} deg", s))
    said.unread_numbers = len(re.findall(_NUM, s)) - said.unread_angles
    return said


def _shapes(text: str) -> list[tuple[float, int, str]]:
    names = "|".join(_SHAPES)
    found = []
    # Only an equilateral triangle has all sides the stated length.
    text = re.sub(r"\b(?:right|isosceles|right-angled)[- ]triangle", "right-angled", text)
    for pattern in (rf"(?<!sides of a )(?<!sides of the ){_DIST}(?:[- ](?:sided?|wide|per[- ]side|a side))?"
                    rf"[- ]({names})",
                    rf"\b({names})s?\s+(?:with|of)\s+{_DIST}",
                    rf"\b({names})[,:]\s+{_DIST} (?:sides|per side|a side)"):
        for match in re.finditer(pattern, text):
            side, shape = (match.group(1), match.group(2)) if match.group(1)[0].isdigit() else match.group(2, 1)
            found.append((float(side), _SHAPES[shape], shape))
    # terse: "square, 5 m, ...", "square, side 4 m"
    for match in re.finditer(rf"(?:^|[.;:]\s*)(?:({names}),\s+(?:sides?\s+)?{_DIST}(?=\s*,)|({names}),?\s+sides?\s+"
                             rf"{_DIST})", text):
        shape = match.group(1) or match.group(3)
        found.append((float(match.group(2) or match.group(4)), _SHAPES[shape], shape))
    for match in re.finditer(rf"\b(\d+) (?:legs|sides) of {_DIST}", text):
        found.append((float(match.group(2)), int(match.group(1)), "path"))
    # "a 10 m by 5 m rectangle", "rectangle 20 m by 10 m", "a rectangle with 9 m and 4 m sides",
    # "rectangle, 12 m long and 6 m wide"
    for match in re.finditer(rf"(?<![\d.])({_NUM})(?: m)? (?:by|x) {_DIST}[- ]rectangle"
                             rf"|\brectangle,?\s+(?:of\s+|with\s+)?({_NUM})(?: m)? (?:by|x|and) {_DIST}"
                             rf"|\brectangle,?\s+{_DIST} long,? (?:and|by) {_DIST} wide", text):
        a, b = (float(x) for x in match.groups() if x is not None)
        found += [(a, 4, "rectangle")] if a == b else [(a, 2, "rectangle"), (b, 2, "rectangle")]
    return sorted(set(found))


def _retrace_findings(text: str, moves: list[_Motion]) -> list[Finding]:
    """A stated retrace: the plan flies the last moves stated before it back, newest first, each the
    reverse of its move (horizontal ones only where it says "horizontal legs"). Where the number is
    not said it is every distance stated before, read only where no step before it has a turn, a
    heading, a height, a slope, a number it cannot read, a joint phrase or a word that lets a move
    span two axes."""
    match = _RETRACE.search(text)
    if match is None:
        return []
    # the clauses before the retrace's own ("..., then come back to the start by reversing those moves")
    earlier = text[:max((m.start() for m in re.finditer(r"[,;:.!?]|\bthen\b", text[:match.start()])), default=0)]
    before = [_read_step(step) for sentence in _sentences(earlier) for step in _steps(sentence)]
    stated = sum(len(said.distances) + len(said.bare) for said in before)
    if any(said.turns or said.headings or said.heights or said.slopes or said.unread_numbers or said.unread_angles
           for said in before) or _JOINT.search(earlier):
        return []
    if not match["n"] and _SPANNING.search(earlier):
        return []  # "one straight move of 8 m back and 6 m left": how many moves is not said
    count = int(match["n"]) if match["n"] else stated
    if not 1 <= count <= min(stated, 8):
        return []
    flown = [m for m in moves if m.counted and (not match["horizontal"] or abs(m.delta[2]) <= DISTANCE_TOLERANCE_M)]
    for at in range(count, len(flown) - count + 1):
        if all(_reverses(flown[at + k], flown[at - 1 - k]) for k in range(count)):
            return []
    legs = f"{count} {'horizontal ' if match['horizontal'] else ''}move{'s' if count > 1 else ''}"
    return [Finding("return", f"the instruction says to fly the last {legs} back in reverse ('{match.group(0)}'), "
                              f"but the plan never flies {'them' if count > 1 else 'it'} back, newest first")]


def _reverses(back: _Motion, out: _Motion) -> bool:
    """Whether ``back`` undoes ``out``: the same world offset the other way."""
    length = math.hypot(*out.delta[:3])
    return math.dist(back.delta[:3], [-v for v in out.delta[:3]]) <= max(DISTANCE_TOLERANCE_M,
                                                                           DISTANCE_TOLERANCE_FRACTION * length)


def _course_findings(text: str, moves: list[_Motion], shapes: list[tuple[float, int, str]]) -> list[Finding]:
    """Squares of one side whose legs the text gives in world terms, a list of compass legs ("north,
    east, south, west"; eight of them for two squares) or a first leg and a way round ("clockwise
    from north", "starting east and turning left"): the plan flies each square's legs, one side
    long and at their bearings, in the text's order, other moves allowed between them; two collinear
    legs in a row may be one move (a figure-8's middle)."""
    sides = {side for side, _, _ in shapes} | {float(next(g for g in m.groups() if g)) for m in _SQUARE_SIDE.finditer(text)}
    if not _SQUARE_WORD.search(text) or {name for _, _, name in shapes} - {"square", "box"} or len(sides) != 1 \
            or _OTHER_SHAPE.search(text) \
            or "vertical plane" in text or _COURSE_REORDERED.search(text):
        return []
    side = sides.pop()
    courses = _courses(text)
    legs = [bearing for course in courses for bearing in course]
    if not legs or len(legs) > 16:
        return []
    at = 0
    for m in moves:
        if at == len(legs):
            break
        dx, dy = m.delta[:2]
        if abs(wrap_delta(math.degrees(math.atan2(dy, dx)) - legs[at])) > FACING_TOLERANCE_DEG:
            continue
        if _close(side, math.hypot(dx, dy)):
            at += 1
        elif _close(2 * side, math.hypot(dx, dy)) and at + 1 < len(legs) and abs(wrap_delta(legs[at + 1] - legs[at])) < 1:
            at += 2
    if at == len(legs):
        return []
    said = "; then ".join(", ".join(_BEARING_NAME[b] for b in course) for course in courses)
    return [Finding("shape", f"the instruction gives the legs of the {side:g} m square{'s' if len(courses) > 1 else ''} as "
                             f"{said}, but the plan does not fly those legs in that order (leg {at + 1} is missing)")]


def _courses(text: str) -> list[list[float]]:
    """The leg bearings of each square whose way round the text states in world terms, in text order."""
    found: list[tuple[int, list[float]]] = []
    runs: list[list[re.Match]] = []
    for chain in _COMPASS_CHAIN.finditer(text):
        if runs and _LEG_LIST_GAP.fullmatch(text[runs[-1][-1].end():chain.start()]):
            runs[-1].append(chain)
        else:
            runs.append([chain])
    masked = text
    for run in runs:
        points = [bearing for chain in run for bearing in _chain_bearings(chain.group(0))]
        start, end = run[0].start(), run[-1].end()
        before = text[max(start - 20, 0):start]
        if len(points) in (4, 8) and None not in points and not _NOT_LEGS.search(before) \
                and not _DISTANCE_BEFORE.search(before) and not _NOT_LEGS_AFTER.match(text[end:]):
            found += [(start + k, points[k:k + 4]) for k in range(0, len(points), 4)]
            masked = masked[:start] + "#" * (end - start) + masked[end:]
    for part in re.finditer(r"(?:(?!\bthen\b)[^.;!?]|\.(?=\d))+", masked):  # sentences and "then" clauses
        position, segment = part.start(), part.group(0)
        if "#" in segment:
            continue  # the square is listed leg by leg: that list says it
        firsts = [(m.start(), _COMPASS[next(g for g in m.groups() if g)]) for m in _FIRST_LEG.finditer(segment)]
        senses: list[tuple[int, int]] = []
        for m in _SQUARE_SENSE.finditer(segment):
            sign = 1 if next(g for g in m.groups() if g) in ("clockwise", "cw", "right") else -1
            if not (senses and senses[-1][1] == sign and not any(senses[-1][0] < f <= m.start() for f, _ in firsts)):
                senses.append((m.start(), sign))
        if firsts and len(firsts) == len(senses):
            for (where, first), (_, sign) in zip(firsts, senses):
                found.append((position + where, [(first + sign * 90.0 * k) % 360.0 for k in range(4)]))
    return [course for _, course in sorted(found)]


def _chain_bearings(chain: str) -> list[float | None]:
    """"north-east" is one bearing, "north-east-south-west" and "north" cardinal points; "north-south"
    and "east-west" are axes, not legs (None)."""
    parts = chain.split("-")
    if len(parts) == 2:
        return [_COMPASS[chain]] if chain in _COMPASS else [None]
    return [_COMPASS[part] for part in parts]


def _sized_shape(text: str, shapes: list[tuple[float, int, str]]) -> bool:
    """Whether the text names a shape with a size ("a 5 m square", "legs of 6 m", "sides 4 m long")."""
    return bool(shapes) or bool(re.search(rf"\b(?:legs?|sides?|edges?)\b[^,;:.]{{0,20}}?{_DIST}|{_DIST}[- ]"
                                                 rf"(?:[a-z]+[- ])?(?:legs?|sides?|edges?|square|box|rectangle"
                                                 rf"|triangle|zig|figure|pattern|loop|lap)", text))


def _laps(text: str, side: float, one_shape: bool) -> int:
    """How many times the text says to fly the shape with this side: "two 5 m squares", "three laps
    of a 3 m square"; where it names ``one_shape``, also "twice round", "two laps of the square",
    "repeat that square"; 1 where it does not say, or says that shapes share a side."""
    if re.search(r"\bshar(?:e|es|ing)\b", text):
        return 1
    names = "|".join(_SHAPES) + "|rectangle"
    size = re.escape(f"{side:g}")
    counts = [int(m.group(1)) for m in re.finditer(rf"(?<![\d.])([2-4]) {size} m[- ](?:{names})e?s\b", text)]
    counts += [int(m.group(1)) for m in re.finditer(
        rf"(?<![\d.])([2-4]) laps? of (?:a |the )?{size} m[- ](?:{names})\b", text)]
    if one_shape:
        counts += [int(m.group(1)) for m in re.finditer(
            rf"(?<![\d.])([2-4]) laps? of (?:a |the |that |this )?(?:{names})\b", text)]
        # "square, 5 m, twice round", not "a square, then spin twice around"
        counts += [int(m.group(1) or 2) for m in re.finditer(
            rf"\b(?:{names})\b(?:(?!\b(?:then|and|turn|spin|rotat\w*|yaw|circl\w*|orbit)\b)[^.;]){{0,30}}?"
            rf"\b(?:twice|([2-4]) times) (?:a)?round\b", text)]
        counts += [2] * len(re.findall(rf"\brepeat (?:that|the|this) (?:{names})\b"
                                       rf"|\b(?:fly|trace|do) (?:that|the|this|the same) (?:{names}) again\b"
                                       rf"|\b(?:fly|trace) it (?:again|once more)\b", text))
    return max(counts, default=1)


_REPEAT = re.compile(r"\b(?:(?P<count>\d+)(?P<more> more)? times|(?P<word>twice|thrice)(?P<word_more> more)?)\b"
                     r"|\b(?P<again>again)\b|\b(?P<repeat>repeat)\b")
# A pronoun right before the count ("do that twice", "the same again", "repeat that hop three times") points
# at the steps before it; one further off ("do the same four moves again") names what the check cannot resolve.
_ANAPHOR = re.compile(r"\b(?:that|this|it|same|pair|like)\b")
_ANAPHOR_AT_END = re.compile(r"\b(?:that|this|it|same|the pair)(?:\s+(?:hop|step|move|climb|drop))?\s*$")
_FILLER = re.compile(r"^(?:\s|\b(?:and|then|now|so|or|but)\b)*$")


def _repetitions(sentences: list[list[_Step]]) -> dict[tuple[str, float], tuple[int, str]]:
    """(kind, size) -> (the fewest moves or turns of that size the text asks for, the phrase that says so)."""
    needs: dict[tuple[str, float], tuple[int, str]] = {}

    def need(key: tuple[str, float], times: int, phrase: str) -> None:
        if times > needs.get(key, (0, ""))[0]:
            needs[key] = (times, phrase)

    for index, sentence in enumerate(sentences):
        for number, step in enumerate(sentence):
            for match in _REPEAT.finditer(step.text):
                if match["repeat"] and re.search(r"\b\d+ (?:more )?times\b|\btwice\b|\bthrice\b", step.text):
                    continue  # "repeat ... three times": the count says how often
                count = int(match["count"]) if match["count"] else _COUNTS.get(match["word"] or "", 2)
                times = count + 1 if match["more"] or match["word_more"] else count
                for key in _scope(sentences, index, number, match):
                    need(key, times, match.group(0))
            # "five 2-metre climbs"
            for match in re.finditer(rf"\b(\d+) ({_NUM}) m\b", step.text):
                if 2 <= int(match.group(1)) <= 10:
                    need(("move", float(match.group(2))), int(match.group(1)), match.group(0))
    return needs


def _scope(sentences: list[list[_Step]], index: int, number: int, match: re.Match) -> list[tuple[str, float]]:
    """The sizes a repetition phrase multiplies, or none where its antecedent is not certain."""
    sentence = sentences[index]
    text = sentence[number].text
    before, after = text[:match.start()], text[match.end():]
    if text.endswith(":"):
        return sorted({key for step in sentence[number + 1:] for key in step.said.counted()})
    if match["repeat"]:
        if not re.fullmatch(r"\s*(?:that|this|it)?\s*", after):
            return []  # "repeat the descent": an antecedent by name
    elif _ANAPHOR.search(before) and not _ANAPHOR_AT_END.search(before):
        return []
    if match["repeat"] or _ANAPHOR_AT_END.search(before):
        # "do it again" after a shape may mean the shape, whose moves are not spelled out.
        earlier = [step.text for s in sentences[:index] for step in s] + [s.text for s in sentence[:number]]
        if _SHAPE_WORDS.search(" ".join(earlier + [before])):
            return []
        scope = {key for step in sentence[:number] for key in step.said.counted()}
        if not scope and index > 0:
            scope = {key for step in sentences[index - 1] for key in step.said.counted()}
        return sorted(scope)
    own = _read_step(before).counted()
    if own or not _FILLER.match(before):
        return own
    earlier = sentence[:number] or (sentences[index - 1] if index > 0 else [])
    return next((step.said.counted() for step in reversed(earlier) if step.said.counted()), [])
