"""The ``roslm`` command: check programs and run the demo (more subcommands join here)."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import config
from .correction import STRATEGIES
from .profiles import PROFILES
from .prompt import ALL_PROMPT_STYLES

SAMPLE_INSTRUCTIONS = {  # per robot profile, for roslm demo
    "drone": "Turn to face the local east, then fly 4 meters left in the drone's body frame.",
    "rover": "Drive 2 meters forward, turn left 90 degrees, then slide 1 meter to the right.",
}
EXPORT_CHECK_INSTRUCTIONS = {  # per robot profile
    "drone": (
        "Climb 4 meters, then turn 60 degrees counterclockwise.",
        "Fly 7 m west in the world frame and then 3 m forward in the body frame.",
        "Take off and rise 6 m. Fly a 4 m square going north, east, south, then west in world axes.",
        "Turn to face south, then move diagonally up and to the right at 30 degrees for 8 meters in the body frame.",
        "Take off, climb 3 m, and fly a 6-metre square by flying forward in the body frame and turning left at each "
        "corner."),
    "rover": (
        "Drive 2 m forward, then turn right 90 degrees.",
        "Slide 1.5 m to the left and go 1 m north.",
        "Drive a 2 m square, turning left at each corner.",
        "Face west, then back up 1 m and come back to where you started.",
        "There is a box ahead: go around it by sliding 1 m right, driving 3 m forward, then sliding 1 m left."),
}


def profile_params(args: argparse.Namespace, overrides: dict | None = None) -> dict:
    """The params file with the command's overrides, validated together. ``--profile``, when given,
    replaces the file's ``robot.profile`` (and a vehicle.backend that the profile has not)."""
    overrides = dict(overrides or {})
    if args.profile:
        overrides["robot.profile"] = args.profile
        if config.load_params(args.params)["vehicle.backend"] not in PROFILES[args.profile].backends:
            overrides["vehicle.backend"] = PROFILES[args.profile].backends[0]
    return config.load_params(args.params, overrides)


def check(args: argparse.Namespace) -> int:
    from .mission import MissionRunner, Rejected
    from .vehicles import VehicleState

    params = profile_params(args)
    profile = PROFILES[params["robot.profile"]]
    start = VehicleState.from_pose(*args.start) if args.start else profile.start
    runner = MissionRunner(profile.shadow(start), config.safety_limits(params), config.execution_limits(params),
                           profile=profile)
    limit = runner.limits.max_text_chars
    raw = Path(args.file).read_bytes()
    try:
        if len(raw) > 4 * limit:  # a UTF-8 character is at most 4 bytes
            raise Rejected(f"file of {len(raw)} bytes exceeds the program limit of {limit} characters")
        try:
            source = raw.decode("utf-8")
        except UnicodeDecodeError as err:
            raise Rejected(f"{args.file} is not UTF-8 text (byte {err.start})") from None
        plan = runner.preflight(source)
    except Rejected as err:
        print(f"REJECTED: {err}")
        return 1
    print(f"ACCEPTED: {len(plan.actions)} actions, {plan.path_length_m:.1f} m, {plan.duration_s:.1f} s")
    for number, action in enumerate(plan.actions, start=1):
        dx, dy, dz, dyaw = action
        print(f"  {number:2d}. dx={dx:+.2f} dy={dy:+.2f} dz={dz:+.2f} m  dyaw={dyaw:+.1f} deg")
    return 0


def demo(args: argparse.Namespace) -> int:
    """The profile's simulator + roslm_node with the shipped model, in one process, on one instruction."""
    from std_msgs.msg import String

    from .composition import LocalGraph

    def show(status: dict) -> None:
        if status["source"] != "vehicle":
            print(f"status: {status['state']}: {status['detail']}")

    overrides = {"robot.profile": args.profile, "vehicle.backend": PROFILES[args.profile].backends[0]}
    instruction = args.instruction or SAMPLE_INSTRUCTIONS[args.profile]
    graph = LocalGraph(overrides, on_status=show)
    try:
        print(f"instruction: {instruction}")
        graph.instructions.publish(String(data=instruction))
        if not graph.spin_until(lambda: graph.terminal(), args.timeout):
            print("timed out waiting for a terminal status")
            return 1
        final = graph.terminal()[0]
        for code in graph.code:
            print(f"--- code ---\n{code}\n------------")
        print("timings:", json.dumps(final["timings"]))
        for number, action in enumerate(final.get("actions", []), start=1):
            print(f"flown action {number}: [dx, dy, dz, dyaw] = {action}")
        x, y, z, yaw = graph.sim.state().pose
        print(f"vehicle now at x={x:.2f} y={y:.2f} z={z:.2f} yaw={yaw:.1f}")
        return 0 if final["state"] == "done" else 1
    finally:
        graph.close()


def evaluate(args: argparse.Namespace) -> int:
    from .evaluation.run import evaluate as run_evaluation
    from .chat_endpoint import ChatEndpoint
    from .evaluation.sources import GgufSource, OpenAISource, ReferenceSource, SelfCorrectingSource

    overrides: dict = {"model.temperature": args.temperature}
    if args.model:  # a model of one's own has no adapter unless --lora names one
        overrides.update({"model.path": args.model, "model.lora_path": ""})
    if args.lora:
        overrides["model.lora_path"] = args.lora
    if args.prompt_style:
        overrides["model.prompt_style"] = args.prompt_style
    if args.max_candidates is not None:
        overrides["model.max_candidates"] = args.max_candidates
    if args.correction_strategy:
        overrides["model.correction_strategy"] = args.correction_strategy
    try:
        params = profile_params(args, overrides)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    profile = PROFILES[params["robot.profile"]]
    if args.source == "reference":
        source = ReferenceSource()
    elif args.source == "gguf":
        from .model import LlamaCppModel
        model = LlamaCppModel.from_params(params)
        source = (SelfCorrectingSource(model, config.correction_settings(params), profile) if args.self_correct
                  else GgufSource(model))
    elif profile is not PROFILES["drone"]:
        print("error: the openai source (the GSCE baseline) writes drone programs only")
        return 2
    else:
        endpoint = ChatEndpoint.from_env(args.base_url, args.api_model, args.api_key)
        source = OpenAISource(endpoint, args.temperature, args.corrective_rounds)
    results = run_evaluation(args.suite, source, args.runs, args.out, profile=profile)
    for name, summary in results["suites"].items():
        ref, strict = summary["reference_rule"], summary["strict"]
        print(f"{name:22s} n={summary['n']:3d}  reference SR {100 * ref['sr']:5.1f}  C {100 * ref['completeness']:5.1f}"
              f"   strict SR {100 * strict['sr']:5.1f}  C {100 * strict['completeness']:5.1f}")
    print(f"wrote {args.out / 'results.json'} and {args.out / 'report.md'}")
    return 0


def synth(args: argparse.Namespace) -> int:
    from .synthesis.run import SynthConfig, base_tokenizer, synthesize
    from .training.common import base_gguf, parse_overrides

    try:
        synth_config = SynthConfig.load(args.config, parse_overrides(args.set))
    except (ValueError, TypeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    teacher = None
    if args.teacher_url:
        from .chat_endpoint import ChatEndpoint
        from .synthesis.teacher import Teacher
        teacher = Teacher(ChatEndpoint.from_env(args.teacher_url, args.teacher_model, args.teacher_api_key))
    tokenizer = base_tokenizer(base_gguf(""))
    stats = synthesize(synth_config, args.out, args.seed, tokenizer, teacher)
    print(f"train {stats['pairs']['train']} pairs, val {stats['pairs']['val']} pairs from {stats['plans']} plans; "
          f"{stats['verification']['failed']} failed verification; "
          f"excluded by decontamination: {stats['decontamination']['excluded']}")
    if "teacher" in stats:
        print(f"teacher: {stats['teacher']['pairs_accepted']} pairs accepted from "
              f"{stats['teacher']['instructions_proposed']} proposed; rejected: {stats['teacher']['rejected']}")
    print(f"wrote {args.out / 'train.jsonl'}, {args.out / 'val.jsonl'} and {args.out / 'stats.json'}")
    return 0


def train(args: argparse.Namespace) -> int:
    from .training.common import config_help, load_config, parse_overrides

    if args.stage == "sft":
        from .training.sft import SFTConfig as Settings, train as run
    else:
        from .training.grpo import GRPOConfig as Settings, train as run
    try:
        settings = load_config(Settings, args.config, parse_overrides(args.set))
    except (ValueError, TypeError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if args.print_config:
        print(config_help(settings), end="")
        return 0
    print(f"adapter saved to {run(settings)}")
    return 0


def recipe(args: argparse.Namespace) -> int:
    from .training import recipe as recipes

    try:
        if args.dry_run:
            print(recipes.describe(args.recipe))
            return 0
        manifest = recipes.run(args.recipe, args.out)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {args.out / 'recipe.json'}" + (f" and {manifest['export']['adapter']}" if manifest["export"] else ""))
    return 0


def export(args: argparse.Namespace) -> int:
    from .training.export import export as run_export

    profile = PROFILES[args.profile]
    prompt_style = args.prompt_style or profile.tuned_prompt
    if prompt_style not in profile.prompts:
        print(f"error: prompt style {prompt_style!r} is not the {profile.name}'s ({', '.join(profile.prompts)})",
              file=sys.stderr)
        return 2
    instructions = args.check_instruction or list(EXPORT_CHECK_INSTRUCTIONS[profile.name])
    adapter, sources = args.adapter[0], None
    weights = args.weights or [1.0] * len(args.adapter)
    if len(weights) != len(args.adapter):
        print(f"error: {len(weights)} weights for {len(args.adapter)} adapters", file=sys.stderr)
        return 2
    if len(args.adapter) > 1:
        from .training.export import CACHE, average_adapters

        try:
            adapter = average_adapters(args.adapter, weights, CACHE / "export" / args.out.stem / "adapter")
        except ValueError as error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        sources = {"adapters": [str(path) for path in args.adapter], "weights": weights}
        print(f"wrote {adapter}: the mean of {len(args.adapter)} adapters")
    if args.rank:
        from .training.export import CACHE, truncate_adapter

        try:
            adapter = truncate_adapter(adapter, args.rank, CACHE / "export" / args.out.stem / "truncated")
        except ValueError as error:
            print(f"error: {error}", file=sys.stderr)
            return 2
        sources = dict(sources or {"adapters": [str(path) for path in args.adapter]}, rank=args.rank)
        print(f"wrote {adapter}: re-factored to rank {args.rank}")
    report = run_export(adapter, args.base, args.out, args.merge, instructions, prompt_style, sources,
                        profile=profile)
    for key in ("check_adapter", "check_merged"):
        if key in report:
            check = report[key]
            print(f"{key}: {check['identical']}/{check['n']} identical programs, "
                  f"{check['same_actions']}/{check['n']} with the same actions as the HF model")
    print(f"wrote {report['adapter']}" + (f" and {report['merged']}" if "merged" in report else ""))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="roslm", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)

    check_cmd = commands.add_parser("check", help="validate a program and print its planned actions")
    check_cmd.add_argument("file")
    check_cmd.add_argument("--params", type=Path, help="ROS params file (default: the shipped config/roslm.yaml)")
    check_cmd.add_argument("--profile", choices=tuple(PROFILES),
                           help="the robot the program is for (default: the params file's robot.profile)")
    check_cmd.add_argument("--start", type=float, nargs=4, metavar=("X", "Y", "Z", "YAW"),
                           help="start pose: the drone's world NED and yaw clockwise (default: hovering at "
                                "[0, 0, -10], yaw 0), the rover's odom ENU with Z 0 and yaw counter-clockwise "
                                "(default: the origin, facing east)")
    check_cmd.set_defaults(run=check)

    eval_cmd = commands.add_parser("eval", help="score a code source on benchmark suites")
    eval_cmd.add_argument("--suite", action="append", required=True,
                          help="a shipped suite (basic, advanced, basic_real_world, advanced_real_world, dev; "
                               "rover_basic, rover_advanced, rover_dev) or a JSONL path (repeatable)")
    eval_cmd.add_argument("--source", choices=("reference", "gguf", "openai"), default="gguf")
    eval_cmd.add_argument("--model", help="GGUF file (default: the shipped model)")
    eval_cmd.add_argument("--lora", help="GGUF LoRA adapter")
    eval_cmd.add_argument("--prompt-style", choices=tuple(ALL_PROMPT_STYLES), help="default: the model's own")
    eval_cmd.add_argument("--profile", choices=tuple(PROFILES),
                          help="the robot: its skills, shadow vehicle, scoring scale and shipped model "
                               "(default: the params file's robot.profile)")
    eval_cmd.add_argument("--params", type=Path, help="ROS params file for model settings")
    eval_cmd.add_argument("--runs", type=int, default=1)
    eval_cmd.add_argument("--temperature", type=float, default=0.0)
    eval_cmd.add_argument("--base-url", help="OpenAI-compatible endpoint, e.g. http://127.0.0.1:8000/v1 (or OPENAI_BASE_URL)")
    eval_cmd.add_argument("--api-model", help="model name for the endpoint (or OPENAI_MODEL)")
    eval_cmd.add_argument("--api-key", help="API key (or OPENAI_API_KEY)")
    eval_cmd.add_argument("--corrective-rounds", type=int, default=0,
                          help="corrective GSCE: evaluate and refine up to N rounds (openai source)")
    eval_cmd.add_argument("--self-correct", action="store_true",
                          help="gguf source: choose programs as roslm_node does (model.max_candidates and friends)")
    eval_cmd.add_argument("--max-candidates", type=int, help="override model.max_candidates for --self-correct")
    eval_cmd.add_argument("--correction-strategy", choices=STRATEGIES,
                          help="override model.correction_strategy for --self-correct")
    eval_cmd.add_argument("--out", type=Path, required=True)
    eval_cmd.set_defaults(run=evaluate)

    synth_cmd = commands.add_parser("synth", help="synthesise a verified, decontaminated fine-tuning dataset")
    synth_cmd.add_argument("--out", type=Path, required=True)
    synth_cmd.add_argument("--config", type=Path, help="synthesis YAML (default: built-in settings, see config/synth.yaml)")
    synth_cmd.add_argument("--seed", type=int, default=0)
    synth_cmd.add_argument("--set", action="append", metavar="KEY=VALUE",
                           help="override one config value after the YAML file (plans=40, keep_comments=true, "
                                "sampler.distance_m=[2,12]); unknown keys are an error")
    synth_cmd.add_argument("--teacher-url", help="OpenAI-compatible endpoint of an LLM teacher (optional)")
    synth_cmd.add_argument("--teacher-model", help="model name at the teacher endpoint")
    synth_cmd.add_argument("--teacher-api-key")
    synth_cmd.set_defaults(run=synth)

    train_cmd = commands.add_parser("train", help="fine-tune: LoRA SFT, then GRPO")
    train_cmd.add_argument("stage", choices=("sft", "grpo"))
    train_cmd.add_argument("--config", type=Path, help="YAML config (config/train_sft.yaml, config/train_grpo.yaml)")
    train_cmd.add_argument("--set", action="append", metavar="KEY=VALUE",
                           help="override one config value (after the YAML file; unknown keys are an error)")
    train_cmd.add_argument("--print-config", action="store_true",
                           help="print the resolved config with each setting's help, and exit")
    train_cmd.set_defaults(run=train)

    recipe_cmd = commands.add_parser("recipe", help="the whole curriculum: synthesis, SFT stages, export (resumable)")
    recipe_cmd.add_argument("recipe", type=Path, help="recipe YAML (config/recipe.yaml)")
    recipe_cmd.add_argument("--out", type=Path, default=Path("runs/recipe"),
                            help="folder for the datasets, stages, export and recipe.json (default: runs/recipe)")
    recipe_cmd.add_argument("--dry-run", action="store_true", help="print the stages and exit")
    recipe_cmd.set_defaults(run=recipe)

    export_cmd = commands.add_parser("export", help="LoRA -> GGUF adapter (and optionally a merged GGUF), checked")
    export_cmd.add_argument("--adapter", type=Path, action="append", required=True,
                            help="PEFT adapter directory; given more than once, their mean is exported")
    export_cmd.add_argument("--weights", type=float, nargs="+", help="one weight per --adapter (default: equal)")
    export_cmd.add_argument("--rank", type=int, default=0,
                            help="re-factor the exported change to this rank by truncated SVD (default: keep it)")
    export_cmd.add_argument("--out", type=Path, required=True, help="GGUF adapter file to write")
    export_cmd.add_argument("--base", default="", help="base GGUF (default: the shipped base)")
    export_cmd.add_argument("--merge", choices=("f16", "q8_0", "q4_k_m"),
                            help="also write a merged standalone GGUF of this type")
    export_cmd.add_argument("--prompt-style", choices=tuple(ALL_PROMPT_STYLES),
                            help="default: the profile's fine-tuned style (compact, rover-compact)")
    export_cmd.add_argument("--profile", choices=tuple(PROFILES), default="drone",
                            help="the robot the adapter writes programs for (its check instructions and shadow vehicle)")
    export_cmd.add_argument("--check-instruction", action="append", help="instruction for the HF/GGUF check")
    export_cmd.set_defaults(run=export)

    demo_cmd = commands.add_parser("demo", help="fly one instruction through roslm_node on the simulated vehicle")
    demo_cmd.add_argument("--profile", choices=tuple(PROFILES), default="drone",
                          help="the robot: drone (roslm_sim_vehicle) or rover (roslm_sim_rover)")
    demo_cmd.add_argument("--instruction", help="default: a sample instruction for the profile")
    demo_cmd.add_argument("--timeout", type=float, default=120.0)
    demo_cmd.set_defaults(run=demo)
    return parser


def main(argv: list[str] | None = None) -> None:
    args = build_parser().parse_args(argv)
    sys.exit(args.run(args))
