# roslm_node parameters for the dev-suite run under the program grammar: the shipped model, model.grammar on.
#   .venv/bin/roslm eval --suite dev --source gguf --params results/dev_grammar/roslm_grammar.yaml --out results/dev_grammar
/**:
  ros__parameters:
    model.grammar: true
