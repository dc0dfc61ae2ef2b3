// placeholder: filled by the fuzzy_c work
