% Regenerates mfeval61_owned_reference.csv: steady-state forces and moments of two MF 6.1 files that
% this repository owns, evaluated by MFeval -- NOT by offhighway.
%
% Files:  ../mf61_front_540_65R28.tir   (the bundled-size MF 6.1 test file; QDZ3/QDZ4/QBZ4/QBZ5 = 0 ...)
%         ../mf61_allterms_540_65R28.tir (a copy of it with every steady-state coefficient non-zero,
%         incl. the camber terms of Mz -- QDZ3 = -0.5, QDZ4, QBZ4, QBZ5, QDZ8..QDZ11 -- and the
%         pressure terms PPX1-4, PPY1-5, PPZ1-2, PPMX1; see ../README.md).  Both are offhighway's own.
% Tool:   MFeval (Marco Furlan, MATLAB File Exchange 63618; validated by its author against the TNO
%         MF-Tyre solver), the copy in github.com/LHRIC/Vogel_SIM at commit
%         f65d838e54f1fbd821f7e47f94a359d7bda49e85 (a 4.3.x release: FITTYP 61/62 = MF 6.1/6.2):
%         +mfeval/Solver.m and +mfeval/readTIR.m, unmodified except that Solver.m is copied to a
%         plain folder as MFSolver.m with its first line "classdef Solver" renamed "classdef MFSolver"
%         (Octave confuses the function mfeval.m with the package +mfeval).
% Shims:  (SHIM_DIR) +coder/extrinsic.m = no-op, +coder/target.m returns false, contains.m =
%         ~isempty(strfind(s, p)) -- functions Octave 7.3 lacks.
% Run in: GNU Octave 7.3.0 (Debian 12 package "octave"), from this folder:
%   git --git-dir=<Vogel_SIM.git> show f65d838e:+mfeval/Solver.m | sed '1s/classdef Solver/classdef MFSolver/' > $D/MFSolver.m
%   git --git-dir=<Vogel_SIM.git> show f65d838e:+mfeval/readTIR.m > $D/readTIR.m
%   MFSOLVER_DIR=$D SHIM_DIR=<shims> octave --no-gui -q generate_mfeval61_owned_reference.m
% Output: 1080 rows, byte-identical on a rerun.  Octave prints MFeval's warning that QSX1-11 and
% QSX12-14 are both non-zero (it then uses Besselink's draft eq. 49, the same sum as MF-Tyre's form)
% and, at exit, "error: ignoring const execution_exception& while preparing to exit" (after the
% file is closed; the CSV is complete).
% Settings: useMode 211 (combined force/moment, alpha_star revoked, input limit checks off), the
% inflation pressure given per row (input column 7: 100, 160, 220 kPa), turn slip off (phit = 0),
% vx = 15 m/s, the fitted (left) side -- no mirroring.  Output: %.15g (15 significant digits).
addpath(getenv('SHIM_DIR')); addpath(getenv('MFSOLVER_DIR'));
names = {'mf61_front_540_65R28.tir', 'mf61_allterms_540_65R28.tir'};
solver = MFSolver();
fid = fopen('mfeval61_owned_reference.csv', 'w');
fprintf(fid, 'file,fz,kappa,alpha,gamma,vx,p,Fx,Fy,Mx,My,Mz\n');
for k = 1:numel(names)
  p = readTIR(fullfile('..', names{k}));
  fzs = [0.3 1.0 1.8] * p.FNOMIN;
  kappas = [-0.15 -0.03 0 0.04 0.2];
  alphas = [-0.12 0 0.05 0.2];
  gammas = [-0.08 0 0.05];
  pressures = [100000 160000 220000];
  vx = 15;
  rows = [];
  for fz = fzs
    for ka = kappas
      for al = alphas
        for ga = gammas
          for pr = pressures
            rows(end+1, :) = [fz ka al ga 0 vx pr];
          end
        end
      end
    end
  end
  out = solver.fullSteadyState(p, rows, 211);
  for i = 1:size(rows, 1)
    fprintf(fid, '%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.15g,%.15g,%.15g,%.15g,%.15g\n', names{k}, rows(i,1), ...
            rows(i,2), rows(i,3), rows(i,4), rows(i,6), rows(i,7), out(i,1), out(i,2), out(i,4), out(i,5), out(i,6));
  end
end
fclose(fid);
