"""Instruction–plan consistency for the rover: does the rehearsed plan drive what the instruction states?

The rover's counterpart of ``consistency.py``, whose number reading (``_normalize``: numbers in words
and digits, "m" and "deg"), sentence and clause splitting, shape reading (``_shapes``), compass words
and ``Finding`` it imports; here in the rover's frames (``rover_contract.py``): odom ENU, yaw
counter-clockwise from east, a holonomic base whose ``gv.move(forward, left)`` slides without turning.
No model is involved. ``check(instruction, plan)`` reads the instruction clause by clause ("drive 2 m
forward", "then strafe left one metre", "turn right 90 degrees", "face north", "go 1.5 m west", "a 2 m
square, turning left at each corner", "three times", "come back to where you started") and finds,
each only where the reading is unambiguous:

* distances: every stated move (a shape's sides once per leg, a repeated clause once per repetition)
  needs a move of its own in the plan. A stated direction ties the move's component along it: a
  compass point along the world axis (north = +y, east = +x); forward, back, left, right along the
  body axes of the heading the plan holds before that move (the base slides: "strafe left 1 m" is
  ``gv.move(0, 1)``). "Go 1 m left" may also be a quarter turn left and a drive forward; "drive 2 m"
  with no direction is forward; a bare number after a direction word is metres up to 8 ("left 2",
  "3 east") and a turn from 10 ("left 90"). A distance whose direction is unsure needs a move of that
  length or with a world or body component of it. One move may account for two stated distances on
  perpendicular axes ("2 m forward and 1 m left at the same time").
* turns: a relative turn with a side ("turn right 90", "rotate 45 degrees counter-clockwise", "a
  quarter turn left") needs a plan turn of that signed size (left positive; 180 either way); a side
  alone ("turn left") a turn that way; a size alone a turn of that size either way. Each stated turn
  needs a turn of its own. A compass heading ("face north", "swing round to west") or a yaw ("a yaw of
  -90") needs a pose at that heading (north = 90 degrees); the start counts.
* returns: "back to (where you) start(ed)", "return to the origin", "come home", "come straight
  back", "retrace your path": the plan ends within 0.3 m of the start, or, where moves follow the return
  or the text reorders steps ("before", "first"), comes back over the start after leaving it.
* shapes and counts: "a 2 m square" (4 sides), "triangle" (3), "pentagon", "hexagon", "a 2 m by 1 m
  rectangle" (2 + 2), "N times", "twice", "again", "repeat that", "do it three times", "three times:
  ...", "two laps of". A shape driven "turning left at each corner" (or "nose first", "facing travel")
  needs its corner turns of the exterior angle that way round and its sides driven forward ("tail
  first": backward); sides listed after the shape ("forward, left, back, right") are its legs.
* waypoints: points written as coordinates, "(2, 1), then (4, 3)", in a sentence that calls them
  waypoints, points, positions or coordinates, are odom metres (east, north) from the start, and so
  are places given from the start ("the point 2 m east and 1 m south of the start"; "... of it" is not
  read); the plan's path passes within 0.3 m of each, in the order given unless the text reorders its
  steps or allows any order. A change of length ("each leg 0.5 m longer") states no move.
* facing back: "face back the way you came" needs, after some move, a heading back along it or
  toward the start (``consistency._face_back``);
* a closing heading: a text whose last clause only faces a heading ("..., and face north", "end up
  facing east", "a yaw of -90") and nothing reorders ends at that heading.
* and where every clause of the instruction is read and every repetition's scope is certain: where
  every stated move is along one axis (a body direction or one of the four compass points), no
  shape or waypoint is named and nothing says to drive two at once ("at the same time",
  "diagonally", "straight", "while"), no plan move along two axes but a return to the start; no more
  moves than the instruction states; where it says nothing of looking around, no more turns than it
  states (a move that is not forward may turn to it and back, a shape that keeps no heading may
  face each leg, one that keeps it turns at no corner: "an octagon, holding heading" has no turn,
  and "a pentagon, left turns" no look aside at a corner); and an instruction made only of closed
  shapes ends where it began, going round the stated way ("clockwise") when it says which; one shape
  is gone round once for each time it is stated (a pentagon whose corners turn 144 degrees is a star
  that goes round twice).

It never claims more than it can see: a clause with a word it does not know states nothing (and turns
the last two checks off), a text that corrects or negates itself ("no, make it 3 m", "not",
"instead"), speaks hypothetically or in units it does not read is not read at all, and a repetition
whose scope may be wider than the nearest clause multiplies only that clause. It does not check the
order of moves.
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field, replace
from typing import Iterable

from .consistency import (_COMPASS, _DIST, _JOINT, _NUM, _POINT, Finding, _face_back, _normalize, _sentences, _shapes,
                          _steps, summary)
from .contract import MOVE_EPSILON_M, TURN_EPSILON_DEG, transition, wrap_delta

__all__ = ["Finding", "Reading", "check", "check_actions", "read", "summary"]

Pose = tuple[float, float, float, float]

DISTANCE_TOLERANCE_M = 0.05
DISTANCE_TOLERANCE_FRACTION = 0.01
TURN_TOLERANCE_DEG = 2.0
HEADING_TOLERANCE_DEG = 2.0
HOME_TOLERANCE_M = 0.3
AXIS_TOLERANCE_M = 0.1  # a move's part along a second axis that makes it a diagonal
SEARCH_BUDGET = 20000  # assignment steps before the distance check gives up (and says nothing)
# A bare number after a direction word: metres up to this, degrees from MIN_BARE_TURN_DEG.
MAX_BARE_DISTANCE_M = 8.0
MIN_BARE_TURN_DEG = 10.0

# A compass point -> the rover's yaw (counter-clockwise from east) and its ENU unit vector.
_YAW = {name: (90.0 - bearing) % 360.0 for name, bearing in _COMPASS.items()}
_WORLD_UNIT = {name: (math.cos(math.radians(yaw)), math.sin(math.radians(yaw))) for name, yaw in _YAW.items()}
# Body (forward, left) unit vectors, and the turn that would make a drive forward go that way.
_BODY_UNIT = {"forward": (1.0, 0.0), "back": (-1.0, 0.0), "left": (0.0, 1.0), "right": (0.0, -1.0)}
_BODY_TURN = {"back": 180.0, "left": 90.0, "right": -90.0}
_COMPASS_RE = rf"\b{_POINT}(?:wards?)?\b"
_COMPASS_WORD = re.compile(_COMPASS_RE)

# Modifiers that say how, not what: blanked before anything is read.
_HOW = re.compile(
    r"\b(?:without (?:any )?(?:turning|rotating|rotation|changing (?:your |the |its )?(?:heading|orientation))"
    r"|no (?:more )?(?:turning|rotation|rotating)(?: at all)?|(?:and )?no turns?"
    r"|(?:while |and )?(?:keeping|holding|maintaining|keep|hold|maintain) (?:your |the |its )?(?:current |present )?"
    r"(?:heading|orientation|yaw|nose)(?: fixed| constant| steady| the same| unchanged| where it is)?"
    r"(?! (?:on |at |to |facing |pointing )?(?:north|south|east|west))"
    r"|(?:with )?(?:the )?(?:heading|nose|orientation|yaw) (?:held|kept|fixed|unchanged|constant|steady)"
    r"(?! (?:on |at |to |facing |pointing )?(?:north|south|east|west))"
    r"|(?:while )?(?:still )?facing the same (?:way|direction)|in place|on the spot"
    r"|(?:at|with) (?:a )?(?:slow|steady|gentle|normal|low) (?:speed|pace)|nice and \w+ly"
    r"|(?:all )?in (?:one|a single) (?:straight )?(?:move|go|motion|line|slide|diagonal)"
    r"|at the same time|simultaneously"
    r"|(?:all )?at once|together|as (?:one|a single) (?:straight )?(?:move|diagonal|slide|motion)"
    r"|in a straight line|in one straight (?:move|slide|line)|one (?:straight )?(?:diagonal|slide)"
    r"|one after the other|in turn|in that order|metres throughout|m throughout|please)\b")
# What says that the rover keeps its heading throughout.
_HELD = re.compile(r"\b(?:without (?:any )?(?:turning|rotating|rotation)(?! (?:a)?round| back)"
                   r"|no (?:turning|rotation|rotating|turns?)\b"
                   r"|(?:keeping|holding|maintaining|keep|hold|maintain) (?:your |the |its )?(?:current )?(?:heading|nose"
                   r"|orientation)|(?:heading|nose|orientation) (?:held|kept|fixed|unchanged|constant|steady))"
                   r"(?! (?:pointed|pointing|facing|towards?|at|on|to)\b)")
# Looking around at a stop: turns the text does not count.
_LOOKING = re.compile(r"\b(?:look|looks|looking|scan|scans|scanning|pan|glance|survey|inspect|check)\b")
# Anything that makes a text not say plainly what to drive: it is not read at all.
_UNREADABLE = re.compile(
    r"\b(?:not|no|never|nor|instead|actually|correction|scratch|ignore|cancel|nevermind|rather|unless|if|except"
    r"|wait|oops|sorry|pretend|imagine|suppose|mirror|mirrored|opposite|cm|feet|foot|ft|inch|inches|yard|yards"
    r"|mm|km|seconds?|secs?|minutes?|speed|m/s|percent|double|triple|halve|minus|plus|radians?)\b"
    r"|n't\b|\d,\d|\bmake (?:that|it)\b|\bas if\b|\b(?:twice|times|half) as\b|\bwith respect to\b|\bhalf (?:of |the )")
# Naming the world frame ties body words to nothing the check can be sure of; "in odom" is blanked.
_WORLD_FRAME = re.compile(r"\b(?:world|global|odom|odometry|map|compass|absolute|fixed|earth|axis|axes|x|y)\b")
_FRAME_PHRASE = re.compile(
    r"\b(?:in|using|within|relative to|on|w\.r\.t\.?) (?:the |its |your |the rover's |the robot's )?(?:own )?"
    r"(?:(?:body|base_link|robot|rover|local|world|global|odom|odometry|map|fixed) )?(?:frame|coordinates|axes"
    r"|coordinate frame|terms)\b|\b(?:in|on) (?:the )?(?:odom|odometry|map|world)\b|\b(?:body|odom)[- ]frame\b")
# "(2, 1)" as a place: only in a sentence that calls such pairs points (rather than, say, a size);
# "the starting point", "on the spot" or "point north" do not.
_WAYPOINT_WORD = re.compile(r"\b(?:waypoints?|points|positions|coordinates|locations)\b")
_POINT_PAIR = re.compile(rf"\(\s*(-?\s?{_NUM})\s*,\s*(-?\s?{_NUM})\s*\)")
# "the point 2 m east and 1 m south of the start": a place given from the start (odom metres); "... of
# it" may mean the start or the place before, so it is not read.
_START_PLACE = (r"(?:(?:the|your) start(?:ing (?:point|spot|position|place|pose))?|where you (?:started|began)"
                r"|the origin|home)")
_OFFSET_POINT = re.compile(rf"{_DIST} (?:to the )?{_POINT}(?:wards?)?(?:,? and {_DIST} (?:to the )?{_POINT}(?:wards?)?)?"
                           rf" of (?:(?P<start>{_START_PLACE})|it)\b")
# "each leg 0.5 m longer", "growing by half a metre": a change of length, not a move of its own; a
# word the check does not know, so that the clause states nothing.
_GROWTH = re.compile(rf"\b(?:grow\w*|increas\w*|lengthen\w*|longer|shorter) by {_DIST}|{_DIST} (?:longer|shorter)\b")
_ANY_ORDER = re.compile(r"\b(?:in )?(?:any|whichever|whatever) order\b")
_ORDER = re.compile(r"\b(?:before|first|prior|beforehand|earlier|previous|previously|opening|closing|last step"
                    r"|last move|in between)\b|\bafter(?! (?:that|this|which)\b)")

# turns
_TURN_VERB = (r"\b(?:turn|turns|turning|turned|rotate|rotates|rotating|spin|spins|spinning|pivot|pivots|pivoting"
              r"|swing|swings|swinging|yaw|yaws|yawing|veer|veers)\b")
_SIDE = (r"\b(?:to (?:the|your) )?(counter[- ]?clockwise|anti[- ]?clockwise|ccw|clockwise|cw|left|right|port|starboard)"
         r"(?:wards?)?\b(?: (?:hand )?side\b)?")
_HALF_TURN = re.compile(rf"{_TURN_VERB}\s+(?:yourself\s+|itself\s+)?(?:a)?round\b|\bu-turn\b|\babout[- ](?:face|turn)\b"
                        r"|\bhalf(?:[- ]a)?[- ]turn\b|\b180 deg turn\b")
_PART_TURN = re.compile(r"\b(?:a |one )?(quarter|eighth|three[- ]quarters?|3[- ]quarters?)[- ](?:of a )?turn\b")
_PART_TURN_DEG = {"quarter": 90.0, "eighth": 45.0}
_YAW_VALUE = re.compile(rf"\byaw\s+(?:of\s+|to\s+|reads\s+|at\s+|=\s*|is\s+)(-\s?)?({_NUM})(?: deg)?")
_ABSOLUTE_ANGLE = re.compile(rf"\b(?:to|face|faces|facing|heading|bearing|angle of|towards?|till|until)\s+"
                             rf"(?:a\s+|the\s+)?"
                             rf"(?:heading\s+|bearing\s+)?(?:of\s+)?-?{_NUM}")
_FACE_WORDS = (r"\b(?:face|faces|facing|faced|point|points|pointing|pointed|look|looks|looking|orient|orientate"
               r"|orientated|oriented|heading|nose|front)\b")
_HEADING = re.compile(rf"(?:{_FACE_WORDS}|{_TURN_VERB})\s+(?:(?:to|toward|towards|the|due|round|around|back|until|till"
                      rf"|so|that|you|you're|it|it's|face|are|is|facing|pointing|straight|exactly|on|at|again"
                      rf"|kept|held|fixed|yourself"
                      rf"|itself|rover|robot|your|its|nose)\s+){{0,4}}"
                      rf"\b{_POINT}\b")

# moves
_FORWARD = r"\bstraight (?:ahead|on)\b|\bforwards?\b|\bahead\b|\bonwards?\b"
_BACK = r"\bin reverse\b|\bbackwards?\b|\bback(?: up| off)?\b|\breverse\b|\breversing\b"
_DIRECTION = re.compile(rf"(?P<forward>{_FORWARD})|(?P<back>{_BACK})"
                        r"|(?P<lateral>\b(?:to (?:the|your) )?(?P<side>left|right)(?:wards?)?\b(?: (?:hand )?side\b)?)"
                        rf"|(?P<world>{_COMPASS_RE})")
_BARE_DIRECTION = (rf"(?:{_FORWARD}|{_BACK}|\b(?:to (?:the|your) )?(?:left|right)\b|{_COMPASS_RE})")
_SLIDE = re.compile(r"\b(?:strafe|strafes|strafing|slide|slides|sliding|sidestep|sidesteps|side-step|shift|shifts"
                    r"|crab|crabs|crabbing|scoot|scoots|sideways|sidewards|laterally)\b")
# "drive 2 m" is forward; "then 2 m" says no direction.
_FORWARD_VERB = re.compile(r"\b(?:drive|drives|driving|go|goes|going|move|moves|moving|roll|rolls|rolling|travel"
                           r"|travels|proceed|continue|advance|advances|creep|creeps|inch|inches|trundle|carry on"
                           r"|keep going|push on)\b")

# A stated move along one axis; and what may let one move span two without a joint phrase.
_AXES = {"forward", "back", "left", "right", "north", "south", "east", "west"}
_SPANNING = re.compile(r"\b(?:diagonal\w*|straight|direct\w*|beeline|while|whilst|smooth\w*|curve|arc|circle|point"
                       r"|position|place|spot|corner|across|slant\w*|single|combined)\b")

# shapes
_SHAPE_NAMES = ("square", "box", "rectangle", "triangle", "pentagon", "hexagon", "octagon")
_CLOSED = {"square": 4, "box": 4, "rectangle": 4, "triangle": 3, "pentagon": 5, "hexagon": 6, "octagon": 8}
_SHAPE_WORD = re.compile(rf"\b({'|'.join(_SHAPE_NAMES)})s?\b")
_SIDE_WORD = r"(?:sides?|legs?|edges?)"
# Sides spelled in ways consistency._shapes does not read, in a sentence that names one shape.
_SIDE_PATTERNS = (
    re.compile(rf"{_DIST}[- ](?:long )?{_SIDE_WORD}\b"),  # "2 m sides", "2 m legs"
    re.compile(rf"\b{_SIDE_WORD}\s+(?:of\s+|are\s+|each\s+|measuring\s+|all\s+)*{_DIST}"),  # "sides of 2 m"
    re.compile(rf"{_DIST}\s+(?:on\s+)?(?:each|every|per|a)\s+(?:side|leg|edge)\b"),  # "2 m a side"
    re.compile(rf"\b(?:each|every)\s+(?:side|leg|edge)\s+(?:is\s+|being\s+|of\s+)?{_DIST}"),
    re.compile(rf"\b(?:square|triangle|pentagon|hexagon|octagon|box)\s+of\s+{_DIST}"),
)
_RECTANGLE_SIDES = re.compile(rf"{_DIST}\s+(?:long|wide)\s+(?:and|by|x)\s+{_DIST}\s+(?:long|wide)\b")
_SHAPE_SENSE = re.compile(r"\b(counter[- ]?clockwise|anti[- ]?clockwise|ccw|clockwise|cw)\b"
                          r"|\b(?:turn\w*|rotat\w*|pivot\w*)\s+(?:\w+\s+)?(left|right)\b"
                          r"|\b(left|right)(?:[- ]hand)? turns?\b")
_SHAPE_TURNING = re.compile(r"\bturn|\brotat|\bcorner|\bpivot|\bnose (?:first|leading)|\btail first"
                            r"|\bfacing (?:the )?(?:direction of )?(?:travel|along|forward)"
                            r"|\bface the direction of travel"
                            r"|\blooking where you go|\binward|\boutward|\bcent(?:re|er)\b")
# A clause with no distance that says how to go round the sentence's shape; "rotate left 90" is a turn.
_SHAPE_MODIFIER = re.compile(rf"\b{_SIDE_WORD}\b|\bcorners?\b|\b(?:turning|rotating|pivoting|turns)\b|clockwise\b"
                             r"|\bnose (?:first|leading)|\btail first"
                             r"|\bfacing (?:the )?(?:direction of )?(?:travel|along"
                             r"|forward|inwards?|outwards?)|\bface the direction of travel|\blooking where you go"
                             r"|\blooking at (?:its|the) cent(?:re|er)"
                             r"|\b(?:driving|moving|going) (?:forwards?|ahead)\b")
# "the first side goes east", "opening leg to the east", "starting eastward": one side goes that way.
_FIRST_LEG = re.compile(
    rf"\b(?:the )?(?:first|opening|initial|starting) (?:side|leg|edge)"
    rf"(?: (?:goes|going|heads|heading|runs|running|is|points"
    rf"|pointing))?(?: (?:to(?:wards?)?|due|along))?(?: the)? (?P<a>{_COMPASS_RE})"
    rf"|\b(?:starting|beginning|opening|setting off)(?: off)?(?: (?:to(?:wards?)?|due))?(?: the)? (?P<b>{_COMPASS_RE})"
    rf"(?! (?:side|leg|edge|corner))"
    rf"|\b(?:starting|beginning|opening) (?:with|on|along) (?:the |a )?(?P<c>{_COMPASS_RE}) (?:side|leg|edge)\b")
# "clockwise from north": where round the shape it starts, which the check does not need.
_START_POINT = re.compile(rf"(?<=clockwise )(?:starting |beginning )?from (?:the )?{_COMPASS_RE}"
                          r"(?: (?:side|corner|point|end))?")
# "... with 2 m sides by moving forward": the first of the sides listed after the shape.
_LISTED_AT_END = re.compile(rf"\bby (?:moving|driving|going|sliding|heading)\s+(?P<dir>{_BARE_DIRECTION})\s*:?\s*$")
_SHAPE_SIDEWAYS = re.compile(r"\binward|\boutward|\bcent(?:re|er)\b|\bsideways|\bstrafing|\bsliding")
_SHAPE_BACKWARD = re.compile(r"\btail first|\bbackwards?\b|\bin reverse\b|\breversing\b")
_SHAPE_VOCABULARY = {
    "with", "of", "by", "x", "sides", "side", "sided", "per", "each", "every", "long", "wide", "legs", "leg",
    "edges", "edge", "corner", "corners", "at", "on", "in", "turning", "turn", "turns", "left", "right", "clockwise",
    "counter-clockwise", "anticlockwise", "anti-clockwise", "counterclockwise", "ccw", "cw", "direction",
    "pattern", "path", "shape", "loop", "lap", "laps", "trace", "make", "do", "outline", "route", "equilateral",
    "regular", "all", "its", "equal", "being", "having", "that", "has", "whose", "are", "going", "round",
    "around", "rectangular", "hand", "left-hand", "right-hand", "deg", "sharp", "nose", "first", "leading",
    "tail", "facing", "travel", "along", "looking", "where", "you", "go", "forward", "forwards", "inward",
    "inwards", "outward", "outwards", "centre", "center", "throughout", "rotating", "rotate", "pivoting",
    "driving", "moving", "measuring", "draw", "is", "traced", "it", *_SHAPE_NAMES, *(n + "s" for n in _SHAPE_NAMES),
}

# "a zig-zag of four 2 m legs that alternate between north-east and south-east"
_ZIGZAG = re.compile(rf"\bzig-?zag\b.*?\b(?P<n>\d+) (?P<d>{_NUM}) m legs?\b.*?\b(?:between|from) (?P<a>{_COMPASS_RE})"
                     rf" (?:and|to) (?P<b>{_COMPASS_RE})")

# repetitions
_REPEAT_COUNT = (r"(?:(?P<count>\d+) (?P<more>more )?times(?: over)?"
                 r"|(?P<word>twice|thrice)(?P<word_more> more)?(?: over)?"
                 r"|(?P<again>again|once more|one more time|a second time|once again))")
_NOT_A_COUNT = r"(?! (?:as|the|further|farther|longer|bigger|around|round|that|the distance))"
# A clause that only repeats: "do that three times", "repeat", "and again", "repeat four times:".
_REPEAT_ONLY = re.compile(
    rf"^(?:(?:and|then|now|so)\s+)*(?:(?P<verb>do|repeat|perform)\s*)?(?P<what>(?:that|this|it|the same|those"
    rf"|these|all that|all of that|all of this|the whole thing|everything|the above|the following|that sequence"
    rf"|this sequence|the sequence|those steps|these steps|that pattern|the pattern|that move|that step"
    rf"|the same thing|the lot)\s*)?(?:{_REPEAT_COUNT}{_NOT_A_COUNT}\s*(?:in (?:a row|total|all)\s*)?)?"
    rf"(?P<colon>:)?\s*$")
_ROUNDS = re.compile(r"^(?:(?:and|then|now|so)\s+)*(?:(?:do|drive|make)\s+)?(?P<count>\d+) (?:rounds?|laps?|loops?"
                     r"|circuits?|repetitions?|reps?) of\s*(?P<colon>:)?\s*$")
_OWN_COUNT = re.compile(rf"\b{_REPEAT_COUNT}{_NOT_A_COUNT}\b|\b(?P<laps>\d+) (?:laps?|rounds?|loops?|circuits?) "
                        r"(?:of|around|round)\b")

# returns
_START = (r"(?:(?:the|your|its|our)\s+)?(?:(?:exact|very|original|initial|same)\s+)?"
          r"(?:start(?:ing)?(?:\s+(?:point|position|spot|place|location|pose|mark))?|origin|beginning"
          r"|initial (?:position|spot|point|location)|original (?:position|spot|point|location|place)"
          r"|home(?: position| base| point)?|where (?:you|it|we|the rover) (?:started|began|set off|were at the start"
          r"|first were)(?: from| out)?)\b(?!\s+(?:heading|orientation|direction|yaw|angle|bearing|facing|pointing"
          r"|height|of|line)\b)")
_RETURN = re.compile(
    r"\b(?:return|returns|returning|back|retrace\w*)\b(?:\s+(?:straight|directly|right|all|the|way|again|to|back"
    rf"|exactly|precisely|up|over|then|yourself|itself|safely|home)){{0,5}}\s+(?:(?:to|into|at)\s+)?{_START}"
    r"|\b(?:come|go|head|drive|get|return|travel|roll|move|reverse|beeline|return)\s+(?:straight\s+|directly\s+"
    r"|right\s+|back\s+)?home\b"
    r"|\b(?:drive|go|head|move|come|get|travel|roll|return|navigate|beeline)\s+(?:(?:straight|directly|right|in|a"
    rf"|straight line|line)\s+)*(?:to|for)\s+{_START}"
    r"|\bretrace (?:your|the|its) (?:whole |entire )?(?:path|steps|route|track|tracks)\b(?:\s+(?:home|back))?"
    r"|\b(?:come|head)\s+(?:straight\s+|directly\s+|right\s+)?back\s*$")
_PARTWAY = re.compile(r"\b(?:halfway|half way|half|part|partway|short|towards?|almost|nearly|close|near|most|within"
                      r"|until|around|about|roughly)\b")

_FILLER = {
    "a", "an", "the", "and", "then", "now", "next", "please", "kindly", "okay", "ok", "alright", "so", "just",
    "also", "to", "of", "for", "by", "exactly", "precisely", "straight", "you", "your", "yourself", "i", "we",
    "me", "us", "want", "need", "would", "like", "could", "can", "will", "should", "must", "let's", "lets",
    "let", "go", "goes", "going", "drive", "drives", "driving", "move", "moves", "moving", "roll", "rolls",
    "rolling", "travel", "travels", "head", "proceed", "continue", "advance", "advances", "come", "get", "make",
    "do", "take", "perform", "carry", "on", "out", "rover", "robot", "bot", "vehicle", "gently", "slowly",
    "carefully", "smoothly", "quickly", "steadily", "finally", "lastly", "last", "afterwards", "afterward",
    "beforehand", "that", "this", "first", "second", "third", "there", "m", "distance", "another", "further",
    "more", "hey", "hi", "thanks", "thank", "cheers", "mate", "be", "is", "are", "with", "at", "keep", "stop",
    "stay", "in", "full", "whole", "all", "way", "little", "bit", "small", "short", "quick", "step", "steps",
    "strafe", "strafes", "strafing", "slide", "slides", "sliding", "sidestep", "sidesteps", "side-step",
    "shift", "shifts", "crab", "crabs", "crabbing", "scoot", "scoots", "sideways", "sidewards", "laterally",
    "creep", "creeps", "inch", "trundle", "turn", "turns", "turning", "turned", "rotate", "rotates", "rotating",
    "spin", "spins", "spinning", "pivot", "pivots", "pivoting", "swing", "swings", "swinging", "yaw", "yaws",
    "yawing", "veer", "veers", "deg", "through", "angle", "degree", "over", "itself", "it", "end", "up",
    "finish", "ending", "finishing", "face", "faces", "facing", "point", "pointing", "look", "looking", "orient",
    "heading", "nose", "front", "once", "done", "after", "when", "from", "here", "start", "off", "right",
    "away", "immediately", "again", "park", "remain", "ahead", "about", "roughly", "approximately", "due",
    "along", "reverse", "reversing", "back", "hand", "side", "push", "where", "were", "was", "started", "began",
    "exact", "very", "original", "initial", "same", "position", "spot", "place", "location", "pose", "mark",
    "origin", "beginning", "home", "base", "its", "our", "gonna", "well", "great", "good", "nice", "simply",
    "directly", "safely", "you're", "till", "reads", "throughout", "followed", "afterwards", "by", "rover's",
    "robot's", "beeline", "gone", "went", "driven", "moved", "travelled", "traveled", "you've", "have", "has",
}
# Of the filler, words that mean something only in a clause that says it: a clause with one of these
# and nothing read from it is not read ("back" alone, "turn" alone, "face" alone).
_HOLLOW = {"turn", "turns", "turning", "turned", "rotate", "rotates", "rotating", "spin", "spins", "spinning",
           "pivot", "pivots", "pivoting", "swing", "swings", "swinging", "yaw", "yaws", "yawing", "veer", "veers",
           "face", "faces", "facing", "point", "pointing", "look", "looking", "orient", "heading", "nose", "front",
           "back", "reverse", "reversing", "right", "again", "about", "roughly", "approximately", "till", "reads",
           "where", "start", "home", "origin", "base", "same", "another", "further", "more", "after", "when",
           "once", "from", "distance", "ahead", "along", "strafe", "strafes", "strafing", "slide", "slides",
           "sliding", "sidestep", "sidesteps", "side-step", "shift", "shifts", "crab", "crabs", "crabbing",
           "scoot", "scoots", "sideways", "sidewards", "laterally", "creep", "creeps", "inch", "trundle", "step",
           "steps", "side", "hand", "position", "spot", "place", "location", "pose", "mark", "beginning", "way",
           "deg", "angle", "degree", "through", "over", "due", "beeline", "followed"}


@dataclass(frozen=True)
class _Move:
    distance: float
    frame: str | None  # "body", "world", or None (a move of this length, or with a component of it)
    word: str = ""  # forward, back, left, right, or a compass point
    slide: bool = True  # False: "go left" may also be a turn that way and a drive forward
    phrase: str = ""
    leg: bool = False  # a side of a closed shape

    @property
    def unit(self) -> tuple[float, float]:
        return _BODY_UNIT[self.word] if self.frame == "body" else _WORLD_UNIT[self.word]

    def describe(self) -> str:
        return f"{self.distance:g} m {self.word}".rstrip() if self.frame else f"{self.distance:g} m"


@dataclass(frozen=True)
class _Turn:
    angle: float | None  # degrees, the size; None: any size
    sign: int  # +1 left (counter-clockwise), -1 right (clockwise), 0 either way
    phrase: str = ""

    def describe(self) -> str:
        side = {1: " left", -1: " right", 0: ""}[self.sign]
        return f"turn{side} {self.angle:g} degrees" if self.angle is not None else f"turn{side}"


@dataclass(frozen=True)
class _Shape:
    sides: tuple[tuple[float, int], ...]  # (length, legs)
    name: str
    sign: int = 0  # the way round: +1 counter-clockwise / left turns, -1 clockwise / right turns, 0 unsaid
    turning: bool = False  # it says to turn at the corners
    leg_word: str | None = None  # the body direction every side is driven in, where the text fixes one
    listed: bool = False  # its sides are clauses of their own ("3 east, 1.5 north, ...")
    first_leg: str | None = None  # the compass point one side goes along ("the first side goes east")
    held: bool = False  # its sentence says to keep the heading

    @property
    def legs(self) -> int:
        return sum(legs for _, legs in self.sides)

    @property
    def values(self) -> set[float]:
        return {side for side, _ in self.sides}


@dataclass
class _Clause:
    text: str
    sentence: int
    moves: list[_Move] = field(default_factory=list)
    turns: list[_Turn] = field(default_factory=list)
    headings: list[tuple[float, str]] = field(default_factory=list)  # (yaw, what the text says)
    shape: _Shape | None = None
    returns: bool = False
    read: bool = True  # every word understood
    count: int = 1  # "strafe left 1 m three times"
    repeat: tuple[str, int] | None = None  # a clause that only repeats: (its scope, n)
    exact: bool = True  # False: "repeat that three times" may mean three more
    leg_word: str | None = None  # a bare direction word listing a shape's side: "forward, left, back, right"

    @property
    def states(self) -> bool:
        return bool(self.moves or self.turns or self.shape)


@dataclass
class Reading:
    """What ``read`` makes of an instruction: the statements the checks compare with a plan."""
    moves: list[_Move] = field(default_factory=list)
    turns: list[_Turn] = field(default_factory=list)
    headings: list[tuple[float, str]] = field(default_factory=list)
    shapes: list[tuple[_Shape, int]] = field(default_factory=list)  # (shape, times)
    returns: bool = False
    return_last: bool = False  # nothing moves after the return, and nothing reorders the text
    waypoints: list[tuple[float, float]] = field(default_factory=list)  # (east, north) m from the start
    ordered: bool = True  # nothing reorders the text ("before", "first")
    final_heading: tuple[float, str] | None = None  # the heading the last clause faces, and nothing after it
    complete: bool = False  # every clause read, every repetition's scope certain
    text: str = ""  # the instruction as read (``_rover_normalize``)
    clauses: list[_Clause] = field(default_factory=list)


@dataclass(frozen=True)
class _Motion:
    before: Pose
    after: Pose

    @property
    def delta(self) -> list[float]:
        return transition(self.before, self.after)

    @property
    def moves(self) -> bool:
        return math.hypot(*self.delta[:2]) > MOVE_EPSILON_M

    @property
    def dyaw(self) -> float:
        return self.delta[3]

    @property
    def turns(self) -> bool:
        return abs(self.dyaw) > TURN_EPSILON_DEG

    @property
    def length(self) -> float:
        return math.hypot(*self.delta[:2])

    def body(self, yaw_deg: float | None = None) -> tuple[float, float]:
        """(forward, left) of the move at the heading it starts from, or at ``yaw_deg``."""
        dx, dy = self.delta[:2]
        yaw = math.radians(self.before[3] if yaw_deg is None else yaw_deg)
        return dx * math.cos(yaw) + dy * math.sin(yaw), -dx * math.sin(yaw) + dy * math.cos(yaw)


def check(instruction: str, plan) -> list[Finding]:
    """Findings where the plan (``rehearsal.Plan`` of the rover profile) does not drive what the
    instruction states."""
    motions = [_Motion(c.before, c.after) for c in plan.calls if c.moved]
    return _check(instruction, motions, tuple(plan.start.pose))


def check_actions(instruction: str, actions: Iterable[Iterable[float]],
                  start: Pose = (0.0, 0.0, 0.0, 0.0)) -> list[Finding]:
    """The same check on ``[dx, dy, dz, dyaw]`` odom transitions (yaw counter-clockwise) driven from ``start``."""
    motions, pose = [], tuple(start)
    for dx, dy, dz, dyaw in actions:
        after = (pose[0] + dx, pose[1] + dy, pose[2] + dz, (pose[3] + dyaw) % 360.0)
        motions.append(_Motion(pose, after))
        pose = after
    return _check(instruction, motions, tuple(start))


def _check(instruction: str, motions: list[_Motion], start: Pose) -> list[Finding]:
    try:
        reading = _read_once(instruction)
        if reading is None:
            return []
        return _findings(reading, motions, start) + _face_back(_normalize(instruction), motions, start)
    except (ArithmeticError, ValueError, KeyError, IndexError, TypeError, RecursionError):
        return []  # what it cannot compute, it cannot read


# reading
@functools.lru_cache(maxsize=256)
def _read_once(instruction: str) -> Reading | None:
    """``read``, once per text: self-correction checks every candidate against the same instruction."""
    return read(instruction)


def read(instruction: str) -> Reading | None:
    """The statements of ``instruction``, or None for a text the check does not read at all."""
    text = _rover_normalize(instruction)
    if len(text) > 2000 or _UNREADABLE.search(_blank(_HOW, text)):
        return None
    waypoints = []
    for sentence in _sentences(text):
        found = [(m.start(), _offset_point(m)) for m in _OFFSET_POINT.finditer(sentence) if m["start"]]
        if _WAYPOINT_WORD.search(sentence):
            found += [(m.start(), (float(m[1].replace(" ", "")), float(m[2].replace(" ", ""))))
                      for m in _POINT_PAIR.finditer(sentence)]
        waypoints += [point for _, point in sorted(found)]
    if waypoints:
        text = _POINT_PAIR.sub("the place", text)  # a word that states nothing ("point" would face)
    text = _GROWTH.sub("growing", _OFFSET_POINT.sub("the place", text))
    clauses: list[_Clause] = []
    for index, sentence in enumerate(_sentences(text)):
        steps = [_bare_numbers(step) for step in _steps(sentence)]
        shape = _sentence_shape(sentence, steps)
        own = [_read_clause(step, index, shape) for step in steps]
        if shape is not None:
            _place_shape(shape, own)
        _place_zigzag(sentence, own)
        clauses += own
    if not clauses:
        return None
    reading = Reading(clauses=clauses, waypoints=waypoints, ordered=not (_ORDER.search(text) or _ANY_ORDER.search(text)),
                      text=text)
    last = clauses[-1]
    if reading.ordered and last.read and len(last.headings) == 1 and not (last.states or last.returns):
        reading.final_heading = last.headings[0]
    times, certain = _multiplicities(clauses)
    for clause, n in zip(clauses, times):
        reading.moves += clause.moves * n
        reading.turns += clause.turns * n
        reading.headings += clause.headings
        if clause.shape is not None:
            shape = clause.shape
            reading.shapes.append((shape, n))
            for side, legs in ([] if shape.listed else shape.sides):
                if shape.leg_word:
                    leg = _Move(side, "body", shape.leg_word, True, shape.name, leg=True)
                else:
                    leg = _Move(side, None, "", True, shape.name, leg=True)
                first = [_Move(side, "world", shape.first_leg, True, shape.name, leg=True)] \
                    if shape.first_leg and len(shape.sides) == 1 and not shape.leg_word else []
                reading.moves += first * n + [leg] * ((legs - len(first)) * n)
            if shape.turning:
                reading.turns += [_Turn(360.0 / shape.legs, shape.sign, shape.name)] * (shape.legs * n - 1)
    returning = [i for i, clause in enumerate(clauses) if clause.returns]
    reading.returns = bool(returning)
    if returning:
        later = clauses[returning[-1] + 1:]
        reading.return_last = not any(c.moves or c.shape or not c.read for c in later) and reading.ordered
    reading.complete = certain and all(clause.read for clause in clauses)
    return reading


def _offset_point(match: re.Match) -> tuple[float, float]:
    """(east, north) metres from the start of an ``_OFFSET_POINT``."""
    east = north = 0.0
    for distance, word in ((match[1], match[2]), (match[3], match[4])):
        if distance is not None:
            ux, uy = _WORLD_UNIT[_compass_name(word)]
            east, north = east + float(distance) * ux, north + float(distance) * uy
    return round(east, 6), round(north, 6)


def _rover_normalize(instruction: str) -> str:
    t = _normalize(instruction.replace("’", "'"))
    t = re.sub(r"\ba (?:metre|meter)\b", "1 m", t)
    t = re.sub(r"\b(?:metres|meters|metre|meter)\b", "m", t)
    t = re.sub(r"\bninety\b", "90", t)
    t = re.sub(r"\bonce (?=(?:you|it|we|the rover)\b)", "after ", t)  # "turn once you've gone 2 m west"
    return re.sub(r"\s+", " ", t).strip()


def _blank(pattern: str | re.Pattern, text: str) -> str:
    return re.sub(pattern, lambda m: " " * len(m.group(0)), text)


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9'.-]*[a-z0-9]", text)


def _bare_numbers(step: str) -> str:
    """A number with no unit next to a direction word: metres ("forward 3", "3 east", "left 1"), or a
    turn where it can only be one ("left 90")."""
    if re.search(_TURN_VERB, step) or re.search(r"\bdeg\b", step) or re.search(_DIST, step):
        return step

    def after(match: re.Match) -> str:
        word, number = match["dir"], float(match["num"])
        lateral = re.fullmatch(r"(?:to (?:the|your) )?(left|right)", word)
        if number <= MAX_BARE_DISTANCE_M:
            return f"{word} {match['num']} m"
        if lateral and number >= MIN_BARE_TURN_DEG:
            return f"turn {lateral.group(1)} {match['num']} deg"
        return match.group(0)

    step = re.sub(rf"(?P<dir>{_BARE_DIRECTION})\s+(?:by\s+|for\s+)?(?P<num>{_NUM})\b(?! m\b| deg\b)", after, step)
    return re.sub(rf"(?<![\d.])(?P<num>{_NUM})\s+(?P<dir>(?:to the |due )?{_BARE_DIRECTION})",
                  lambda m: f"{m['num']} m {m['dir']}" if float(m["num"]) <= MAX_BARE_DISTANCE_M else m.group(0), step)


def _sentence_shape(sentence: str, steps: list[str]) -> _Shape | None:
    """The one closed shape with stated sides in a sentence, and how the sentence says to go round it."""
    names = {match.group(1) for match in _SHAPE_WORD.finditer(sentence)}
    if len(names) != 1:
        return None
    name = names.pop()
    found = {(side, legs) for side, legs, shape in _shapes(sentence) if shape == name}
    if name == "rectangle":
        for match in _RECTANGLE_SIDES.finditer(sentence):
            found |= {(float(match.group(1)), 2), (float(match.group(2)), 2)}
        sides = tuple(sorted(found))
        if len(sides) == 1 and sides[0][1] == 4:
            pass
        elif not (len(sides) == 2 and all(legs == 2 for _, legs in sides)):
            return None
    else:
        values = {side for side, _ in found}
        for pattern in _SIDE_PATTERNS:
            values |= {float(match.group(1)) for match in pattern.finditer(sentence)}
        if len(values) != 1:
            return None
        sides = ((values.pop(), _CLOSED[name]),)
    shape = _Shape(sides, name)
    related = " ".join(_blank(_HOW, step) for step in steps
                       if _shape_related(step, shape) and _within_shape_words(step, shape))
    signs = set()
    for match in _SHAPE_SENSE.finditer(related):
        word = match.group(1) or match.group(2) or match.group(3)
        signs.add(-1 if word in ("clockwise", "cw", "right") else 1)
    turning = bool(_SHAPE_TURNING.search(related))
    firsts = {_compass_name(next(g for g in match.groups() if g)) for match in _FIRST_LEG.finditer(related)}
    leg_word = None
    if turning and not _SHAPE_SIDEWAYS.search(related):
        leg_word = "back" if _SHAPE_BACKWARD.search(related) else "forward"
    return _Shape(sides, name, signs.pop() if len(signs) == 1 else 0, turning, leg_word,
                  first_leg=firsts.pop() if len(firsts) == 1 else None, held=bool(_HELD.search(sentence)))


def _compass_name(word: str) -> str:
    return re.sub(r"wards?$", "", word).replace(" ", "-")


def _shape_related(step: str, shape: _Shape) -> bool:
    """A clause that names the shape, gives its side ("2 m a side") or says how to go round it ("turning
    left at each corner", "nose first")."""
    if _SHAPE_WORD.search(step):
        return True
    if _FIRST_LEG.search(step):
        return True
    step = _blank(_START_POINT, step)
    distances = [float(v) for v in re.findall(_DIST, step)]
    if distances:
        return all(d in shape.values for d in distances) and bool(re.search(rf"\b(?:{_SIDE_WORD}|long|wide)\b", step)) \
            and not _COMPASS_WORD.search(_blank(_LISTED_AT_END, step))
    return not _COMPASS_WORD.search(step) and bool(_SHAPE_MODIFIER.search(step))


def _within_shape_words(step: str, shape: _Shape) -> bool:
    s = _blank(_START_POINT, _blank(_LISTED_AT_END, _blank(_FIRST_LEG, _blank(_FRAME_PHRASE, _blank(_HOW, step)))))
    s = _blank(_DIST, s)
    for word in _words(s):
        if word in _SHAPE_VOCABULARY or word in _FILLER:
            continue
        try:
            if float(word) in shape.values or float(word) == 360.0 / shape.legs:
                continue
        except ValueError:
            pass
        return False
    return True


def _place_shape(shape: _Shape, clauses: list[_Clause]) -> None:
    """Give the sentence's shape to its first clause that names it. Sides listed after it ("forward,
    left, back, right", "3 east, 1.5 north, ...") are its legs, and so are as many sides as it has listed
    before it."""
    owner = next((c for c in clauses if c.shape is not None), None)
    if owner is None:
        return
    for clause in clauses:
        if clause is not owner:
            clause.shape = None
    later = clauses[clauses.index(owner) + 1:]
    listed = [c for c in [owner] + later if c.leg_word]
    explicit = [c for c in later if c.moves and all(m.distance in shape.values for m in c.moves)]
    earlier = [c for c in clauses[:clauses.index(owner)]
               if c.moves and all(m.distance in shape.values for m in c.moves)]
    if not explicit and not listed and len(earlier) == shape.legs:
        explicit = earlier  # "forward 1 m, right 1 m, back 1 m and left 1 m: a 1 m square"
    if explicit:
        if len(explicit) == shape.legs and not listed and all(len(c.moves) == 1 for c in explicit):
            for c in explicit:
                c.moves = [_Move(m.distance, m.frame, m.word, m.slide, shape.name, leg=True) for m in c.moves]
        else:
            owner.read = False  # some sides listed: those are all it states
        owner.shape = replace(owner.shape, listed=True)
    elif listed:
        if len(listed) == shape.legs and len(shape.sides) == 1:
            side = shape.sides[0][0]
            for c in listed:
                frame = "world" if c.leg_word in _WORLD_UNIT else "body"
                c.moves = [_Move(side, frame, c.leg_word, True, shape.name, leg=True)]
            owner.shape = replace(owner.shape, listed=True)
        elif len(listed) == shape.legs:
            pass  # a rectangle's sides by direction: which is the long one is not said
        else:
            owner.read = False
        for c in listed:
            c.read = c.read and len(listed) == shape.legs


def _place_zigzag(sentence: str, clauses: list[_Clause]) -> None:
    """A zig-zag of N legs alternating between two compass points: its legs, by the clause that names it."""
    match = _ZIGZAG.search(sentence)
    if not match or not 2 <= int(match["n"]) <= 30:
        return
    first, second = _compass_name(match["a"]), _compass_name(match["b"])
    for clause in clauses:
        if "zig" in clause.text:
            n, d = int(match["n"]), float(match["d"])
            # which point the first leg goes to is not always said: half the legs each way, at least
            clause.moves = [_Move(d, "world", point, True, clause.text) for point in (first, second)] * (n // 2)
            clause.moves += [_Move(d, None, phrase=clause.text)] * (n % 2)
            clause.read = False  # what else the sentence says of it (the turns) is not read
        elif re.fullmatch(rf"\s*(?:and |to )?{_COMPASS_RE}\s*", clause.text):
            clause.read, clause.moves = False, []


def _read_clause(step: str, sentence: int, shape: _Shape | None) -> _Clause:
    clause = _Clause(step, sentence)
    s = _blank(_FRAME_PHRASE, _blank(_HOW, step))

    rounds = _ROUNDS.match(s.strip())
    if rounds:
        clause.repeat = ("colon" if rounds["colon"] else "following", int(rounds["count"]))
        return clause
    only = _REPEAT_ONLY.match(s.strip())
    counted = only and (only["count"] or only["word"] or only["again"])
    if only and (counted or only["verb"] == "repeat"):
        n = _count(only) if counted else 2
        what = (only["what"] or "").strip()
        if only["colon"]:
            kind = "colon"
        elif what == "the following":
            kind = "following"
        elif what:
            kind = "anaphor"  # "do that twice", "repeat this three times": what the sentence said before it
        elif only["again"] or only["more"] or only["word_more"] or only["verb"] == "repeat":
            kind = "previous"  # "and again", "twice more", "repeat"
        else:
            kind = "either"  # "three times": the clauses before it, or else those after it
        clause.repeat = (kind, n)
        clause.exact = not (only["verb"] == "repeat" and counted and not only["more"] and not only["word_more"])
        return clause
    said = False  # something was read from the clause
    own = list(_OWN_COUNT.finditer(s))
    if len(own) > 1:
        clause.read = False
        return clause
    if own:
        match = own[0]
        if match["laps"]:
            clause.count = int(match["laps"])
        elif not match["again"]:  # "drive 1 m forward again" is one more statement, not a repetition
            clause.count = _count(match)
        s = _blank(re.escape(match.group(0)), s)
        said = True

    if _RETURN.search(s):
        if _PARTWAY.search(s) or re.search(_DIST, s):
            clause.read = False
            return clause
        clause.returns = True
        s = _blank(_RETURN, s)
        said = True

    if shape is not None and _shape_related(s, shape):
        if _SHAPE_WORD.search(s):
            clause.shape = shape
        at_end = _LISTED_AT_END.search(s)
        if at_end:
            clause.leg_word = _direction_word(next(_DIRECTION.finditer(at_end["dir"])))
        clause.read = _within_shape_words(s, shape) and all(float(v) in shape.values for v in re.findall(_DIST, s))
        return clause
    if _SHAPE_WORD.search(s):
        clause.read = False  # a shape the check cannot size, or an obstacle ("a box in the way")
        return clause
    if shape is not None:
        listed = re.fullmatch(rf"\s*(?:(?:then|and|by|moving|driving|going|sliding)\s+)*({_BARE_DIRECTION})\s*", s)
        if listed:
            clause.leg_word = _direction_word(next(_DIRECTION.finditer(listed.group(1))))
            return clause

    distances = [float(v) for v in re.findall(_DIST, s)]
    has_turn = bool(re.search(_TURN_VERB, s) or re.search(r"\bdeg\b", s) or _HALF_TURN.search(s)
                    or _PART_TURN.search(s))
    if distances and has_turn:
        clause.read = False
        return clause
    if distances:
        s = _read_move(s, distances, clause)
    else:
        s = _read_turns(s, clause)
    said = said or clause.states or bool(clause.headings)
    leftover = _words(s)
    if any(w not in _FILLER for w in leftover):
        clause.read = False
        clause.moves, clause.turns, clause.headings = [], [], []  # a return still holds
    elif not said:
        clause.read = clause.read and not any(w in _HOLLOW for w in leftover)
    return clause


def _count(match: re.Match) -> int:
    if match["count"]:
        n = int(match["count"])
        return n + 1 if match["more"] else n
    if match["word"]:
        n = {"twice": 2, "thrice": 3}[match["word"]]
        return n + 1 if match["word_more"] else n
    return 2


def _direction_word(match: re.Match) -> str:
    if match["world"]:
        return _compass_name(match.group("world"))
    return "forward" if match["forward"] else "back" if match["back"] else match["side"]


def _read_move(s: str, distances: list[float], clause: _Clause) -> str:
    world_frame = bool(_WORLD_FRAME.search(clause.text))
    slide = bool(_SLIDE.search(s))
    directions = list(_DIRECTION.finditer(s))
    if len(distances) > 1 or len(directions) > 1 or (world_frame and directions and not directions[0]["world"]):
        # "1 m north 2 m east", "forward 2 m in the world frame": lengths only, and only in plain words
        rest = _words(_blank(_DIRECTION, _blank(_DIST, s)))
        clause.read = False
        if all(w in _FILLER for w in rest):
            clause.moves = [_Move(d, None, phrase=clause.text) for d in distances if d > 0]
        return _blank(r".+", s)
    d = distances[0]
    if d <= 0:
        clause.read = False
        return s
    if directions:
        match = directions[0]
        word = _direction_word(match)
        if match["world"]:
            clause.moves.append(_Move(d, "world", word, True, clause.text))
        else:
            clause.moves.append(_Move(d, "body", word, slide or word == "forward", clause.text))
        s = s[:match.start()] + " " * (match.end() - match.start()) + s[match.end():]
    elif slide:
        clause.moves.append(_Move(d, None, phrase=clause.text))  # "strafe 1 m": which side is not said
    elif _FORWARD_VERB.search(s):
        clause.moves.append(_Move(d, "body", "forward", True, clause.text))  # "drive 2 m"
    else:
        clause.moves.append(_Move(d, None, phrase=clause.text))  # "then 2 m"
        clause.read = False
    return _blank(_DIST, s)


def _read_turns(s: str, clause: _Clause) -> str:
    yaw = _YAW_VALUE.search(s)
    if yaw:  # "a yaw of -90": the rover's own convention
        value = float(yaw.group(2)) * (-1 if yaw.group(1) else 1)
        clause.headings.append((value % 360.0, f"yaw {value:g}"))
        return _blank(_SIDE, _blank(_YAW_VALUE, s))
    if _ABSOLUTE_ANGLE.search(s):  # "turn to 90 degrees": a heading in a convention the text does not name
        clause.read = False
        return _blank(r".+", s)
    headings = list(_HEADING.finditer(s))
    if headings:
        for match in headings:
            word = match.group(1).replace(" ", "-")
            clause.headings.append((_YAW[word], word))
        s = _blank(_HEADING, s)
        return _blank(_SIDE, s)  # "turn left to face north": the short way decides the side, not the text
    if _COMPASS_WORD.search(s):
        clause.read = False  # "head north": no distance, no heading the check can be sure of
        return _blank(r".+", s)
    if _HALF_TURN.search(s):
        clause.turns.append(_Turn(180.0, 0, clause.text))
        return _blank(_SIDE, _blank(_HALF_TURN, s))
    sides = {(-1 if m.group(1) in ("clockwise", "cw", "right", "starboard") else 1) for m in re.finditer(_SIDE, s)}
    if len(sides) > 1:
        clause.read = False
        return _blank(r".+", s)
    sign = sides.pop() if sides else 0
    angles = [float(v) for v in re.findall(rf"({_NUM}) deg\b", s)]
    if re.search(_TURN_VERB, s):
        angles += [float(v) for v in re.findall(rf"(?<![\d.-]){_NUM}(?! deg\b| m\b)", s)]
    part = _PART_TURN.search(s)
    if part:
        if part.group(1) not in _PART_TURN_DEG:
            clause.read = False  # "three quarters of a turn": the short way round is the other side
            return _blank(r".+", s)
        angles.append(_PART_TURN_DEG[part.group(1)])
        s = _blank(_PART_TURN, s)
    if not (re.search(_TURN_VERB, s) or angles):
        return s
    if len(angles) > 1:
        clause.read = False
        return _blank(r".+", s)
    if angles:
        a = angles[0]
        if abs(wrap_delta(a)) <= TURN_EPSILON_DEG or a > 360:
            clause.read = False  # "turn 360 degrees": the plan cannot show it
            return _blank(r".+", s)
        clause.turns.append(_Turn(a, sign, clause.text))
    elif sign:
        clause.turns.append(_Turn(None, sign, clause.text))
    else:
        clause.read = False
        return _blank(r".+", s)
    return _blank(_SIDE, _blank(rf"{_NUM}(?: deg)?", s))


def _multiplicities(clauses: list[_Clause]) -> tuple[list[int], bool]:
    """How many times each clause is driven, at least, and whether that count is certain.

    A repetition multiplies the nearest clause that states something in its scope: before it ("drive
    1 m, turn left, twice": at least the turn twice; a repetition that is a sentence of its own: the
    whole sentence before), or after it ("three times: ..." all that follow in the sentence). Where the
    scope may be wider, the count is a lower bound and not certain."""
    times = [clause.count for clause in clauses]
    certain = True

    def same_sentence(i: int, indices: Iterable[int]) -> list[int]:
        return [j for j in indices if clauses[j].sentence == clauses[i].sentence and clauses[j].repeat is None]

    for i, clause in enumerate(clauses):
        if clause.count > 1 and any(c.states for c in clauses[:i] if c.sentence == clause.sentence):
            certain = False  # "drive 1 m and turn left four times": the count may cover the drive too
        if clause.repeat is None:
            continue
        kind, n = clause.repeat
        certain = certain and clause.exact
        before = same_sentence(i, range(i))
        after = same_sentence(i, range(i + 1, len(clauses)))
        if kind == "colon":
            if not any(clauses[j].states for j in after):
                certain = False
            for j in after:
                certain = certain and times[j] == 1
                times[j] = max(times[j], n)
            continue
        if kind == "either":
            kind = "previous" if any(clauses[j].states for j in before) else "following"
        if kind == "anaphor":
            scope = [j for j in before if clauses[j].states]
            if scope and all(clauses[j].read for j in before) and not any(times[j] > 1 for j in scope):
                stating_before = [j for j in range(i) if clauses[j].states and clauses[j].repeat is None]
                certain = certain and stating_before == scope
                for j in scope:
                    times[j] = max(times[j], n)
                continue
            kind = "previous"
        if kind == "following":
            scope = [j for j in after if clauses[j].states]
            nearest = scope[0] if scope else None
            others = after
        else:
            if not any(clauses[j].states for j in before):
                # "Drive 1 m forward and turn left. Do that four times.": the whole sentence before
                before = [j for j in range(i)
                          if clauses[j].sentence == clause.sentence - 1 and clauses[j].repeat is None]
                scope = [j for j in before if clauses[j].states]
                if scope and not any(clauses[j].count > 1 for j in before) and \
                        all(clauses[j].read for j in before) and not after:
                    stating_before = [j for j in range(i) if clauses[j].states and clauses[j].repeat is None]
                    certain = certain and stating_before == scope
                    for j in scope:
                        times[j] = max(times[j], n)
                    continue
            scope = [j for j in before if clauses[j].states]
            nearest = scope[-1] if scope else None
            others = before
        if nearest is None:
            certain = False
            continue
        stating_before = [j for j in range(i) if clauses[j].states and clauses[j].repeat is None]
        wider = stating_before != [nearest] if kind == "previous" else len(scope) > 1
        if wider or any(not clauses[j].read for j in others) or times[nearest] > 1:
            certain = False
        times[nearest] = max(times[nearest], n)
    return times, certain


# checking
def _close(stated: float, driven: float) -> bool:
    return abs(stated - driven) <= max(DISTANCE_TOLERANCE_M, DISTANCE_TOLERANCE_FRACTION * stated)


def _fits_move(move: _Move, motions: list[_Motion], index: int) -> bool:
    m = motions[index]
    if move.frame is None:
        dx, dy = m.delta[:2]
        return any(_close(move.distance, abs(v)) for v in (m.length, dx, dy, *m.body()))
    if move.frame == "world":
        ux, uy = move.unit
        return _close(move.distance, ux * m.delta[0] + uy * m.delta[1])
    f, l = move.unit
    forward, left = m.body()
    if _close(move.distance, f * forward + l * left):
        return True
    if not move.slide and index > 0 and motions[index - 1].turns and not motions[index - 1].moves:
        turned = motions[index - 1]  # "go 1 m left" as a quarter turn left and a drive forward
        if abs(wrap_delta(turned.dyaw - _BODY_TURN[move.word])) <= TURN_TOLERANCE_DEG or \
                (move.word == "back" and abs(abs(turned.dyaw) - 180.0) <= TURN_TOLERANCE_DEG):
            forward, left = m.body(turned.before[3])
            return _close(move.distance, f * forward + l * left)
    return False


def _world_unit(move: _Move, m: _Motion) -> tuple[float, float] | None:
    if move.frame == "world":
        return move.unit
    if move.frame == "body":
        f, l = move.unit
        yaw = math.radians(m.before[3])
        return f * math.cos(yaw) - l * math.sin(yaw), f * math.sin(yaw) + l * math.cos(yaw)
    return None


def _shareable(a: _Move, b: _Move, m: _Motion) -> bool:
    """Whether one move can account for both: two directed distances on perpendicular axes."""
    ua, ub = _world_unit(a, m), _world_unit(b, m)
    return ua is not None and ub is not None and abs(ua[0] * ub[0] + ua[1] * ub[1]) < 0.1


def _assign(stated: list[_Move], motions: list[_Motion], moving: list[int]) -> bool | None:
    """Whether each stated move can have a move of its own (two on perpendicular axes may share one);
    None when the search runs out of budget."""
    options = [[i for i in moving if _fits_move(s, motions, i)] for s in stated]
    if _matched(options, {}) == len(stated):
        return True
    fitting = {i: [k for k in range(len(stated)) if i in options[k]] for i in moving}
    capacity = {i: 2 for i, ks in fitting.items()
                if any(_shareable(stated[a], stated[b], motions[i]) for a in ks for b in ks if a < b)}
    if _matched(options, capacity) < len(stated):
        return False  # not even with every move that could be shared shared
    order = sorted(range(len(stated)), key=lambda k: len(options[k]))
    held: dict[int, list[int]] = {}
    budget = [SEARCH_BUDGET]

    def place(position: int) -> bool:
        if position == len(order):
            return True
        budget[0] -= 1
        if budget[0] < 0:
            raise TimeoutError
        k = order[position]
        for i in options[k]:
            holders = held.get(i, [])
            if len(holders) >= 2 or (holders and not _shareable(stated[holders[0]], stated[k], motions[i])):
                continue
            held.setdefault(i, []).append(k)
            if place(position + 1):
                return True
            held[i].pop()
        return False

    try:
        return place(0)
    except TimeoutError:
        return None


def _matched(options: list[list[int]], capacity: dict[int, int]) -> int:
    """The most statements that distinct plan motions account for, motion i taking ``capacity[i]`` (1
    if absent) of them (bipartite matching by augmenting paths); ``options[k]``: the motions statement k fits."""
    owner: dict[tuple[int, int], int] = {}

    def augment(k: int, seen: set[tuple[int, int]]) -> bool:
        for i in options[k]:
            for slot in range(capacity.get(i, 1)):
                if (i, slot) in seen:
                    continue
                seen.add((i, slot))
                if (i, slot) not in owner or augment(owner[(i, slot)], seen):
                    owner[(i, slot)] = k
                    return True
        return False

    return sum(augment(k, set()) for k in range(len(options)))


def _fits_turn(turn: _Turn, dyaw: float) -> bool:
    if turn.angle is None:
        return dyaw * turn.sign > 0 or abs(abs(dyaw) - 180.0) <= TURN_TOLERANCE_DEG
    size = wrap_delta(turn.angle)
    if abs(abs(size) - 180.0) <= TURN_TOLERANCE_DEG:
        return abs(abs(dyaw) - 180.0) <= TURN_TOLERANCE_DEG
    if turn.sign == 0:
        return abs(abs(dyaw) - abs(size)) <= TURN_TOLERANCE_DEG
    return abs(wrap_delta(dyaw - turn.sign * size)) <= TURN_TOLERANCE_DEG


def _match_turns(stated: list[_Turn], dyaws: list[float]) -> int:
    """The most stated turns that distinct plan turns account for."""
    return _matched([[i for i, dyaw in enumerate(dyaws) if _fits_turn(turn, dyaw)] for turn in stated], {})


def _findings(reading: Reading, motions: list[_Motion], start: Pose) -> list[Finding]:
    findings: list[Finding] = []
    moving = [i for i, m in enumerate(motions) if m.moves]
    turning = [motions[i].dyaw for i in range(len(motions)) if motions[i].turns]
    poses = [start] + [m.after for m in motions]

    def driven() -> str:
        parts = []
        for i in moving:
            forward, left = motions[i].body()
            parts.append(f"({forward:.3g} forward, {left:.3g} left)")
        return ", ".join(parts) or "none"

    # distances and their directions
    stated = reading.moves
    missing = [s for s in stated if not any(_fits_move(s, motions, i) for i in moving)]
    reported: set[str] = set()
    for s in missing:
        if s.describe() in reported:
            continue
        reported.add(s.describe())
        if s.frame is None:
            findings.append(Finding("distance", f"the instruction states {s.distance:g} m, but no move in the plan is "
                                                f"{s.distance:g} m long (moves, body frame: {driven()})"))
        else:
            ux, uy = s.unit
            sized = any(_close(s.distance, motions[i].length) or _close(s.distance, abs(along)) for i in moving
                        for along in ([ux * motions[i].delta[0] + uy * motions[i].delta[1]] if s.frame == "world"
                                      else [ux * motions[i].body()[0] + uy * motions[i].body()[1]]))
            kind = "direction" if sized else "distance"  # a move of that size goes another way
            findings.append(Finding(kind, f"the instruction says {s.describe()}, but no move in the plan goes "
                                          f"{s.distance:g} m {s.word} (moves, body frame: {driven()})"))
    if not missing and stated:
        if _assign(stated, motions, moving) is False:
            counts: dict[str, int] = {}
            for s in stated:
                counts[s.describe()] = counts.get(s.describe(), 0) + 1
            findings.append(Finding("repetition", "the instruction states " + ", ".join(
                f"{n} move{'s' if n > 1 else ''} of {what}" for what, n in counts.items())
                + f", but the plan has no separate move for each (it has {len(moving)} moves)"))

    # turns
    if reading.turns:
        matched = _match_turns(reading.turns, turning)
        if matched < len(reading.turns):
            flown = ", ".join(f"{'left' if d > 0 else 'right'} {abs(d):.3g}" for d in turning) or "none"
            absent = [t for t in reading.turns if not any(_fits_turn(t, d) for d in turning)]
            if absent:
                said = "; ".join(sorted({t.describe() for t in absent}))
                findings.append(Finding("turn", f"the instruction says to {said}, but the plan never turns so "
                                                f"(turns: {flown})"))
            else:
                findings.append(Finding("repetition", f"the instruction states {len(reading.turns)} turns, but only "
                                                      f"{matched} of them have a plan turn of their own "
                                                      f"(turns: {flown})"))
    # headings
    for yaw, word in sorted(set(reading.headings)):
        if not any(abs(wrap_delta(p[3] - yaw)) <= HEADING_TOLERANCE_DEG for p in poses):
            findings.append(Finding("heading", f"the instruction says to face {word} ({yaw:g} degrees), but the "
                                               f"plan never does (it ends at {poses[-1][3] % 360:.0f} degrees)"))
    if reading.final_heading is not None:
        yaw, word = reading.final_heading
        if abs(wrap_delta(poses[-1][3] - yaw)) > HEADING_TOLERANCE_DEG:
            findings.append(Finding("heading", f"the instruction ends facing {word} ({yaw:g} degrees), but the "
                                               f"plan ends at {poses[-1][3] % 360:.0f} degrees"))
    # waypoints: along the path, each leg a straight segment
    legs = list(zip(poses, poses[1:])) or [(start, start)]

    def nearest(point: tuple[float, float], leg: tuple[Pose, Pose]) -> tuple[float, float]:
        return _nearest_on_leg((start[0] + point[0], start[1] + point[1]), leg)

    def passes(point: tuple[float, float], leg: tuple[Pose, Pose]) -> bool:
        return nearest(point, leg)[0] <= HOME_TOLERANCE_M

    if reading.ordered:  # each point further along the path than the one before
        reached, leg, along = 0, 0, 0.0
        while reached < len(reading.waypoints) and leg < len(legs):
            gap, t = nearest(reading.waypoints[reached], legs[leg])
            if gap <= HOME_TOLERANCE_M and t >= along:
                reached, along = reached + 1, t
            else:
                leg, along = leg + 1, 0.0
        missed = reading.waypoints[reached:]
    else:
        missed = [w for w in reading.waypoints if not any(passes(w, leg) for leg in legs)]
    if missed:
        east, north = missed[0]
        how = "reaches it out of order" if any(passes(missed[0], leg) for leg in legs) else "never reaches it"
        findings.append(Finding("waypoint", f"the instruction gives the point ({east:g}, {north:g}) m from the "
                                            f"start, but the plan {how}"))
    # returns
    if reading.returns:
        gap = math.dist(poses[-1][:2], start[:2])
        if reading.return_last:
            if gap > HOME_TOLERANCE_M:
                findings.append(Finding("return", f"the instruction says to come back to the start, but the plan "
                                                  f"ends {gap:.3g} m from it"))
        else:
            away = [math.dist(p[:2], start[:2]) > HOME_TOLERANCE_M for p in poses]
            if any(away) and all(away[away.index(True):]):
                findings.append(Finding("return", f"the instruction says to come back to the start, but the plan "
                                                  f"never comes back over it (it ends {gap:.3g} m away)"))
    # what a complete reading can say
    if reading.complete and len(stated) >= 2 and not reading.shapes and not reading.waypoints \
            and all(s.word in _AXES and not s.leg for s in stated) \
            and not _JOINT.search(reading.text) and not _SPANNING.search(reading.text):
        # every stated move along one axis and nothing driven at once: no plan move along two, bar a
        # return to the start ("go north 3 m and east 3 m, then go home" is two moves and a return)
        for i in moving:
            m = motions[i]
            if min(map(abs, m.body())) > AXIS_TOLERANCE_M and min(map(abs, m.delta[:2])) > AXIS_TOLERANCE_M and not (
                    reading.returns and math.dist(m.after[:2], start[:2]) <= HOME_TOLERANCE_M):
                findings.append(Finding("joint", f"the plan drives a {m.length:.3g} m move along two axes at once, "
                                                 f"but the instruction states each move along one axis"))
                break
    if reading.complete and not reading.returns:
        if len(moving) > len(stated):
            findings.append(Finding("steps", f"the instruction states {len(stated)} move"
                                             f"{'s' if len(stated) != 1 else ''}, but the plan has {len(moving)}"))
        # a stated turn or heading is one turn at most, a move that is not forward may turn to it and
        # back, a shape may turn at each corner unless it keeps its heading, and a clause with a turn verb
        # that states no turn of its own (read as a shape's way round, say) may still be one
        allowed = (len(reading.turns) + len(reading.headings)
                   + sum(2 * (not move.leg and move.word not in ("", "forward")) for move in reading.moves)
                   + sum(_corner_turns(shape) * times for shape, times in reading.shapes)
                   + sum(not (clause.turns or clause.headings) and bool(re.search(_TURN_VERB, clause.text))
                         for clause in reading.clauses))
        if len(turning) > allowed and not _LOOKING.search(" ".join(clause.text for clause in reading.clauses)):
            findings.append(Finding("steps", f"the instruction asks for at most {allowed} turn"
                                             f"{'s' if allowed != 1 else ''}, but the plan has {len(turning)}"))
        shaped = [s for s in stated if s.leg]
        if reading.shapes and len(shaped) == len(stated):
            gap = math.dist(poses[-1][:2], start[:2])
            if gap > HOME_TOLERANCE_M:
                name = reading.shapes[0][0].name
                findings.append(Finding("shape", f"the instruction asks for a closed {name}, but the plan ends "
                                                 f"{gap:.3g} m from where it began"))
            else:
                signs = {shape.sign for shape, _ in reading.shapes}
                area = _signed_area([p[:2] for p in poses])
                scale = min(side for shape, _ in reading.shapes for side, _ in shape.sides) ** 2
                if len(signs) == 1 and (sign := signs.pop()) and area * sign < -0.25 * scale:
                    way = "counter-clockwise (left)" if sign > 0 else "clockwise (right)"
                    findings.append(Finding("shape", f"the instruction asks for a {reading.shapes[0][0].name} "
                                                     f"driven {way}, but the plan goes round the other way"))
                elif len(reading.shapes) == 1 and (rounds := _rounds([motions[i] for i in moving])) is not None \
                        and abs(rounds) != reading.shapes[0][1]:
                    shape, times = reading.shapes[0]
                    findings.append(Finding("shape", f"the instruction asks for a {shape.name}"
                                                     f"{f' {times} times' if times > 1 else ''}, but the plan's "
                                                     f"path goes round {abs(rounds)} times (a star, or a lap too many)"))
    return findings


def _corner_turns(shape: _Shape) -> int:
    """The turns a lap of ``shape`` may take beyond its stated corner turns: the last corner's for a
    turning shape (its stated turns count one fewer), none for one that keeps its heading, and one
    per leg for one that may face each leg."""
    if shape.turning:
        return 1
    return 0 if shape.held else shape.legs


def _rounds(moves: list[_Motion]) -> int | None:
    """How many times a closed path of straight ``moves`` goes round (its travel direction's total
    turn over 360, counter-clockwise positive: 1 for a simple polygon, 2 for a pentagram); None where a
    move doubles back on the one before, which goes round neither way."""
    directions = [math.degrees(math.atan2(m.delta[1], m.delta[0])) for m in moves]
    turns = [wrap_delta(b - a) for a, b in zip(directions, directions[1:] + directions[:1])]
    if not turns or any(abs(abs(t) - 180.0) < 1.0 for t in turns):
        return None
    return round(sum(turns) / 360.0)


def _nearest_on_leg(point: tuple[float, float], leg: tuple[Pose, Pose]) -> tuple[float, float]:
    """How far ``point`` is from the straight leg between two poses, and where along it (0 to 1) the
    nearest place is."""
    (ax, ay), (bx, by) = leg[0][:2], leg[1][:2]
    dx, dy = bx - ax, by - ay
    t = 0.0 if dx == dy == 0 else max(0.0, min(1.0, ((point[0] - ax) * dx + (point[1] - ay) * dy) / (dx * dx + dy * dy)))
    return math.dist(point, (ax + t * dx, ay + t * dy)), t


def _signed_area(points: list[tuple[float, float]]) -> float:
    """Shoelace area of the closed path: positive counter-clockwise."""
    return 0.5 * sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(points, points[1:] + points[:1]))
