## ridelab golden data: MATLAB's Sugeno aggregation (every rule's singleton kept, weights
## summed by wtaver/wtsum), replacing the toolkit's, which merges singletons at the same
## location with AggMethod (max, ...). Copied into private/ of a temporary toolkit copy.
function fuzzy_output = aggregate_output_sugeno (fis, rule_output)
  fuzzy_output = [];
  num_rules = columns (fis.rule);
  num_outputs = columns (fis.output);
  for i = 1 : num_outputs
    unagg = rule_output(:, (i-1)*num_rules+1 : i*num_rules);
    keep = unagg(2, :) != 0;
    next = struct ('index', i, 'aggregated_output', unagg(:, keep));
    if (i == 1)
      fuzzy_output = next;
    else
      fuzzy_output = [fuzzy_output, next];
    endif
  endfor
endfunction
