# accelerate launch --config_file config/accelerate_multi_gpu.yaml -m ro_slm_ros.training sft --config ...
# Data parallel (DDP) over all the GPUs of one machine; set num_processes to their number. Precision
# comes from the training config (precision: auto is bf16 autocast on GPUs that have bf16), not from
# here. Each process trains batch_size pairs a step, so a step sees batch_size x grad_accum x
# num_processes pairs: divide batch_size or grad_accum by the GPU count to keep the CPU recipe's batch.
compute_environment: LOCAL_MACHINE
distributed_type: MULTI_GPU
num_machines: 1
machine_rank: 0
num_processes: 8
gpu_ids: all
mixed_precision: "no"
main_training_function: main
rdzv_backend: static
same_network: true
use_cpu: false
downcast_bf16: "no"
debug: false
