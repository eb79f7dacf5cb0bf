# roslm train grpo: GRPO from the SFT adapter with the execution reward, through TRL's GRPOTrainer (CPU, 2 threads).
# Sized to the session: sampling runs in fp32 through transformers, the slow part on this CPU.
adapter: runs/sft/adapter
dataset: data/synth
out: runs/grpo
base: ""
prompt_style: compact
steps: 16
group_size: 4
temperature: 0.9
max_new_tokens: 224
learning_rate: 0.00002
complex_share: 0.7
reward: execution          # execution (simulator, deterministic) or judge (LLM over an OpenAI-compatible endpoint)
judge_base_url: ""         # for reward: judge (or OPENAI_BASE_URL)
judge_model: default
judge_api_key: ""
precision: auto          # bf16 autocast only where the hardware has bf16; fp32 on this AVX2 CPU
threads: 2
checkpoint_every: 5
seed: 0
families: []
