## ridelab golden data: evaluates one .fis with the patched toolkit on rows of inputs and
## writes a CSV: the inputs, then the outputs for each number of sample points.
##   octave-cli eval_golden.m TOOLKIT_DIR FIS_FILE INPUT_CSV OUTPUT_CSV POINTS...
args = argv ();
addpath (args{1});
fis = readfis (args{2});
inputs = dlmread (args{3}, ',');
points = reshape (cellfun (@str2num, args(5:end)), 1, []);
fid = fopen (args{4}, 'w');
nin = columns (fis.input);
nout = columns (fis.output);
fprintf (fid, '# golden data for %s by GNU Octave %s + fuzzy-logic-toolkit (MATLAB defuzz)\n', ...
         args{2}, OCTAVE_VERSION);
fprintf (fid, '# columns: %d inputs, then %d outputs for each of points =', nin, nout);
fprintf (fid, ' %d', points);
fprintf (fid, '\n');
for r = 1 : rows (inputs)
  x = inputs(r, :);
  line = sprintf ('%.17g,', x);
  ok = true;
  for p = points
    y = evalfis (x, fis, p);
    if (any (isnan (y)))
      ok = false;  # Octave's Sugeno gives NaN when no rule fires; not a MATLAB number
    endif
    line = [line sprintf('%.17g,', y)];
  endfor
  if (ok)
    fprintf (fid, '%s\n', line(1:end-1));
  endif
endfor
fclose (fid);
