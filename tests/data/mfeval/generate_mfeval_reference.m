% Regenerates mfeval_reference.csv: steady-state forces and moments of two third-party
% PAC2002 (MF 5.2) property files, evaluated by MFeval -- NOT by offhighway.
%
% Tool:   MFeval (Marco Furlan, MATLAB File Exchange 63618, "evaluates Magic Formula 5.2,
%         6.1 and 6.2 tyre models"; validated by its author against the TNO MF-Tyre solver).
%         The copy used: github.com/LHRIC/Vogel_SIM, commit f65d838e54f1fbd821f7e47f94a359d7bda49e85,
%         files mfeval.m, +mfeval/Solver.m, +mfeval/readTIR.m (a 4.3.x release: FITTYP 6/21 = MF5.2).
% Run in: GNU Octave 7.3 (Debian 12 package "octave"), with three shims Octave lacks:
%         coder.extrinsic (no-op), coder.target (false), contains (strfind).  Because Octave
%         confuses the function mfeval with the package +mfeval, the class +mfeval/Solver.m is
%         copied to a plain folder as MFSolver.m (first line renamed, nothing else changed) and
%         called as MFSolver().fullSteadyState(params, inputs, useMode), which is what mfeval.m does.
% Usage:  octave --no-gui -q generate_mfeval_reference.m   (with MFSOLVER_DIR and SHIM_DIR on the path,
%         TIR_DIR = the folder holding the two .tir files, e.g. /work/shared/reference/tir)
%
% Settings: useMode = 211 (combined force/moment, alpha_star revoked, input limit checks off --
% offhighway neither clamps inputs nor uses alpha_star).  FITTYP is set to 6 (MF 5.2): the MAN
% file (PAC2002) has no FITTYP, the Goodyear/FEDA file says FITTYP = 5 (PAC2002 as well), which
% MFeval refuses.  Coefficients a file does not give are set to the MF-Tyre defaults (0, scaling
% factors 1) instead of MFeval's own example values, so that both tools see the same tyre.
addpath(getenv('SHIM_DIR')); addpath(getenv('MFSOLVER_DIR'));
tirdir = getenv('TIR_DIR');
files = {'MAN_5t_pacejka.tir', '335_65R22_5_G275MSA_60psi.tir'};
fid = fopen('mfeval_reference.csv', 'w');
fprintf(fid, 'file,fz,kappa,alpha,gamma,vx,Fx,Fy,Mx,My,Mz\n');
solver = MFSolver();
for k = 1:numel(files)
  % MFeval's reader expects every non-comment line outside [SHAPE] to hold "=": the Goodyear file's
  % tables ({pen fz} rows, BOTTOMING_CURVE ...) are dropped in a temporary copy (outside the repository)
  txt = strsplit(fileread(fullfile(tirdir, files{k})), "\n");
  tmp = [tempname() '.tir']; ft = fopen(tmp, 'w');
  for i = 1:numel(txt)
    l = strtrim(txt{i});
    if isempty(l) || any(l(1) == '[$!') || any(l == '=')
      fprintf(ft, '%s\n', txt{i});
    end
  end
  fclose(ft);
  p = readTIR(tmp); delete(tmp);
  p.FITTYP = 6;
  if k == 1
    fzs = [0.5 1.0 1.6] * p.FNOMIN;
    kappas = [-0.15 -0.03 0 0.04 0.2];
    alphas = [-0.12 0 0.05 0.2];
  else
    % the parameters this file lacks, at the MF-Tyre defaults (as offhighway's reader sets them)
    for name = {'PDX3','QBZ10','QSY3','QSY4','REX1','REX2','REY1','REY2','RHY2'}
      p.(name{1}) = 0;
    end
    p.LGAX = 1; p.LVMX = 1;
    fzs = [0.6 1.0 1.3] * p.FNOMIN;
    kappas = [-0.3 -0.05 0 0.03];
    alphas = [-0.15 0 0.04 0.15];
  end
  gammas = [-0.06 0 0.04];
  vx = 15;
  rows = [];
  for fz = fzs
    for ka = kappas
      for al = alphas
        for ga = gammas
          rows(end+1, :) = [fz ka al ga 0 vx];
        end
      end
    end
  end
  out = solver.fullSteadyState(p, rows, 211);
  for i = 1:size(rows, 1)
    fprintf(fid, '%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n', files{k}, rows(i,1), ...
            rows(i,2), rows(i,3), rows(i,4), rows(i,6), out(i,1), out(i,2), out(i,4), out(i,5), out(i,6));
  end
end
fclose(fid);
