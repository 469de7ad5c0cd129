% Regenerates mfeval61_reference.csv: steady-state forces and moments of a third-party MF 6.1
% property file, evaluated by MFeval -- NOT by offhighway.
%
% File:   MagicFormula61_Parameters.tir, the MF 6.1 sample file MFeval ships (FITTYP 61,
%         NOMPRES 260 kPa, PRESMIN/PRESMAX 200/400 kPa), in the copy of
%         github.com/girish-radhakrishnan-250894/electronic_stability_control at commit
%         f9b7396ac0e3e27ce9d640a1993e2ef9085e3d74 (that repository states no licence, so the file
%         is not stored here: tests/tire/test_mf6_third_party.py reads it when present).
% Tool:   MFeval (Marco Furlan, MATLAB File Exchange 63618; validated by its author against the TNO
%         MF-Tyre solver), the copy in github.com/LHRIC/Vogel_SIM at commit
%         f65d838e54f1fbd821f7e47f94a359d7bda49e85 (a 4.3.x release: FITTYP 61/62 = MF 6.1/6.2),
%         +mfeval/Solver.m and +mfeval/readTIR.m -- the same copy and shims as
%         tests/data/mfeval/generate_mfeval_reference.m (Solver.m copied as MFSolver.m, first line renamed;
%         coder.extrinsic, coder.target and contains shimmed).
% Run in: GNU Octave 7.3 (Debian 12 package "octave"):
%         MFSOLVER_DIR=... SHIM_DIR=... TIR_DIR=<folder of the .tir> octave --no-gui -q generate_mfeval61_reference.m
% Settings: useMode 211 (combined force/moment, alpha_star revoked, input limit checks off), the
% inflation pressure given per row (input column 7), turn slip off (phit = 0), vx = 15 m/s.
addpath(getenv('SHIM_DIR')); addpath(getenv('MFSOLVER_DIR'));
name = 'MagicFormula61_Parameters.tir';
p = readTIR(fullfile(getenv('TIR_DIR'), name));
solver = MFSolver();
fzs = [0.4 1.0 1.6] * p.FNOMIN;
kappas = [-0.15 -0.03 0 0.04 0.2];
alphas = [-0.12 0 0.05 0.2];
gammas = [-0.06 0 0.04];
pressures = [220000 260000 340000];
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
fid = fopen('mfeval61_reference.csv', 'w');
fprintf(fid, 'file,fz,kappa,alpha,gamma,vx,p,Fx,Fy,Mx,My,Mz\n');
for i = 1:size(rows, 1)
  fprintf(fid, '%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.12g,%.12g,%.12g,%.12g,%.12g\n', name, rows(i,1), rows(i,2), ...
          rows(i,3), rows(i,4), rows(i,6), rows(i,7), out(i,1), out(i,2), out(i,4), out(i,5), out(i,6));
end
fclose(fid);
