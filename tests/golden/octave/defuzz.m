## ridelab golden data: MATLAB's defuzz.m formulas, replacing the fuzzy-logic-toolkit's own
## (which uses trapz for centroid and returns a sample index for bisector). Copied over
## defuzz.m in a temporary copy of the toolkit by tests/golden/generate.
function crisp_x = defuzz (x, y, defuzz_method)
  switch (defuzz_method)
    case {'centroid', 'bisector', 'mom', 'som', 'lom'}
      if (sum (y) == 0)
        crisp_x = (x(1) + x(end)) / 2;   # MATLAB: no rule fired -> middle of the range
        return;
      endif
  endswitch
  switch (defuzz_method)
    case 'centroid'
      crisp_x = sum (x .* y) / sum (y);
    case 'bisector'
      total = sum (y);
      acc = 0;
      for k = 1 : length (x)
        acc = acc + y(k);
        if (acc >= total / 2)
          break;
        endif
      endfor
      crisp_x = x(k);
    case 'mom'
      crisp_x = mean (x(y == max (y)));
    case 'som'
      tmp = x(y == max (y));
      [~, which] = min (abs (tmp));
      crisp_x = tmp(which);
    case 'lom'
      tmp = x(y == max (y));
      [~, which] = max (abs (tmp));
      crisp_x = tmp(which);
    case 'wtaver'
      ## here x are the singleton locations and y their heights
      crisp_x = sum (y .* x) / sum (y);
    case 'wtsum'
      crisp_x = sum (y .* x);
    otherwise
      error ("unknown defuzzification method %s", defuzz_method);
  endswitch
endfunction
