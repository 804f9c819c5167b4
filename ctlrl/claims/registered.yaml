# Seed counts fixed before the runs that judge them (claims/registry.py). Written by
# `ctlrl register`; an entry is never changed once committed. n: seeds per side the test is read on.
profiles:
  paper:
    6.14-td3-sac-above:
      SAC-Lagrangian final STL return:
        design_min: 2
        leaning: holds
        n: 5
        pilot:
          date: '2026-12-23'
          estimate: -38.14991
          seeds: 2
          source: results/reference/paper
          status: undecided
        power_n: 5
    6.5-case1-trades-reward:
      STL final - first:
        design_min: 2
        leaning: holds
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 40.69626
          seeds: 3
          source: results/reference/paper
          status: undecided
        power_n: 8
    6.6-case2-sooner:
      Case 1 - Case 2 first step:
        design_min: 2
        leaning: holds
        n: 5
        pilot:
          date: '2026-12-23'
          estimate: 370000.0
          seeds: 2
          source: results/reference/paper
          status: undecided
        power_n: 5
    6.8-success-follows:
      Pearson r per run:
        design_min: 2
        leaning: holds
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 0.852548
          seeds: 4
          source: results/reference/paper
          status: undecided
        power_n: 8
  quick:
    3.10-adapts-rising:
      share of seeds leaving after k = 200 and ending below 0.05:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.10-adapts-rising/authors:
      share of seeds leaving after k = 200 and ending below 0.05:
        capped: 38 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 16
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.6
          seeds: 10
          source: results/reference/quick
          status: undecided
        power_n: 38
    3.10-adapts-rising/selected:
      share of seeds leaving after k = 200 and ending below 0.05:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.10-adapts-rising/spread:
      share of seeds leaving after k = 200 and ending below 0.05:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.1
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.11-leaves-and-returns:
      share of seeds leaving and returning:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.11-leaves-and-returns/authors:
      share of seeds leaving and returning:
        capped: 38 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 16
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.6
          seeds: 10
          source: results/reference/quick
          status: undecided
        power_n: 38
    3.11-leaves-and-returns/selected:
      share of seeds leaving and returning:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.11-leaves-and-returns/spread:
      share of seeds leaving and returning:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.2
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.12-plain-naf-fails:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 2.546421
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.13-3.14-plain-naf-does-not-adapt:
      'falling: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 2.996564
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      'rising: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 14.422916
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.13-3.14-plain-naf-does-not-adapt/authors:
      'falling: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 2.900826
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      'rising: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 10.605567
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.13-3.14-plain-naf-does-not-adapt/selected:
      'falling: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 2.996564
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      'rising: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 14.422916
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.13-3.14-plain-naf-does-not-adapt/spread:
      'falling: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 3.233093
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      'rising: ||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 47.417886
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.3-actions-near-zero:
      max_j |mu_j*(0)|:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.3-actions-near-zero/selected:
      max_j |mu_j*(0)|:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.047072
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.3-actions-near-zero/spread:
      max_j |mu_j*(0)|:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.071842
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.4-large-xi2:
      v3 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.4-large-xi2/selected:
      v3 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.4-large-xi2/spread:
      v3 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.4-near-own-system:
      v1 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -1226.076687
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v1 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.997778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v2 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -6547.725328
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v2 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v3 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -92.772578
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v3 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.666667
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -90.120034
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.644444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -126243.839862
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -89931.81638
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -108.056822
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.755556
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -114.893739
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.8
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.4-near-own-system/selected:
      v1 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -1226.076687
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v1 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.997778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v2 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -6547.725328
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v2 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v3 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -92.772578
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v3 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.666667
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -90.120034
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.644444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -753.623858
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.8
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -659.367161
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.822222
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -103.791013
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.746667
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -108.873137
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.8
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.4-near-own-system/spread:
      v1 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -1331.810279
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v1 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v2 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -1009.257794
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v2 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.128889
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v3 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -91.100291
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v3 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.686667
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -88.202882
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v4 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.644444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -790.554609
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v5 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.8
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -189.034976
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v6 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.924444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -121.864946
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v7 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.777778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 G near:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: -101.01925
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      v8 good:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.8
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-case2-small-xi2:
      good where xi2 < 10:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      good where xi2 >= 10:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.85
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-case2-small-xi2/authors:
      good where xi2 < 10:
        design_min: 2
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
      good where xi2 >= 10:
        design_min: 2
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.975
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    3.6-case2-small-xi2/selected:
      good where xi2 < 10:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      good where xi2 >= 10:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.9
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-case2-small-xi2/spread:
      good where xi2 < 10:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      good where xi2 >= 10:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.95
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-cases-1-5-everywhere:
      case 1 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.977778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      case 5 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.982222
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-cases-1-5-everywhere/authors:
      case 1 good fraction:
        design_min: 4
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
      case 5 good fraction:
        design_min: 4
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    3.6-cases-1-5-everywhere/selected:
      case 1 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.977778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      case 5 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.982222
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-cases-1-5-everywhere/spread:
      case 1 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.993333
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      case 5 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.993333
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-cases-3-4-fail-somewhere:
      case 3 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.893333
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      case 4 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.744444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-cases-3-4-fail-somewhere/authors:
      case 3 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.965926
          seeds: 3
          source: results/reference/quick
          status: holds
      case 4 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.975556
          seeds: 3
          source: results/reference/quick
          status: holds
    3.6-cases-3-4-fail-somewhere/selected:
      case 3 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.904444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      case 4 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.757778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.6-cases-3-4-fail-somewhere/spread:
      case 3 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.935556
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      case 4 good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.877778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.7-case1-stabilises:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 4.469197
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.7-case1-stabilises/selected:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 4.469197
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.7-case1-stabilises/spread:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.099615
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.8-case2-does-not:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 4.554917
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.8-case2-does-not/selected:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 3.878447
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.8-case2-does-not/spread:
      '||x|| at the end':
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.424337
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-all8-except-one:
      fails at (0.95, 5.5):
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      fails elsewhere:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 45.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-all8-except-one/authors:
      fails at (0.95, 5.5):
        design_min: 4
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
      fails elsewhere:
        design_min: 4
        leaning: does not hold
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 0.666667
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 8
    3.9-all8-except-one/selected:
      fails at (0.95, 5.5):
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      fails elsewhere:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 27.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-all8-except-one/spread:
      fails at (0.95, 5.5):
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
      fails elsewhere:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 38.0
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-q12-fails-large-xi2:
      good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.993333
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-q12-fails-large-xi2/authors:
      good where xi2 > 35:
        design_min: 2
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.006667
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    3.9-q12-fails-large-xi2/selected:
      good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.993333
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-q12-fails-large-xi2/spread:
      good where xi2 > 35:
        design_min: 2
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.46
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-q124-everywhere:
      good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.984444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-q124-everywhere/authors:
      good fraction:
        design_min: 4
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    3.9-q124-everywhere/selected:
      good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.984444
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    3.9-q124-everywhere/spread:
      good fraction:
        design_min: 4
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.997778
          note: 'one seed: no spread, n is the design''s'
          seeds: 1
          source: results/reference/quick
          status: undecided
    4.10-extended-learns:
      extended - latest no delays:
        design_min: 2
        leaning: holds
        n: 6
        pilot:
          date: '2026-12-23'
          estimate: -0.950802
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 6
    4.11-response-settles:
      share of seeds settled:
        capped: no seed count up to 1000 would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 8
        leaning: holds
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.666667
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: null
    4.12-algorithms:
      DDPG tau 10 final:
        design_min: 2
        leaning: does not hold
        n: 15
        pilot:
          date: '2026-12-23'
          estimate: -4.703401
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 15
    4.12-long-tau-learns:
      tau 10 final:
        design_min: 2
        leaning: does not hold
        n: 15
        pilot:
          date: '2026-12-23'
          estimate: -4.703401
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 15
      tau 16 - tau 10:
        capped: 158 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: holds
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -0.699943
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 158
      tau 8 - tau 10:
        design_min: 2
        leaning: holds
        n: 5
        pilot:
          date: '2026-12-23'
          estimate: 0.48172
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 5
    4.12-short-tau-fails:
      tau 10 - tau 6:
        design_min: 2
        leaning: holds
        n: 12
        pilot:
          date: '2026-12-23'
          estimate: 0.935748
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 12
      tau 16 - tau 6:
        capped: 188 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: holds
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.235805
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 188
    4.12-tau10-learns/critic-scaled:
      critic-scaled tau 10 final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-24'
          seeds: 0
          source: 'none: declared before any run of chapter4-pendulum-extended-factors (issue 45)'
          status: not run
    4.12-tau10-learns/sb3:
      SB3 tau 10 final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-24'
          seeds: 0
          source: 'none: declared before any run of chapter4-pendulum-extended-sb3 finished (issue 45)'
          status: not run
    4.13-peer-parity:
      project DDPG - SB3 DDPG final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    4.13-s2-learns/s2-s-actions:
      s = 2 final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any run of the reading (issue 45)'
          status: not run
    4.13-s2-learns/s2-trig:
      s = 2 final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any run of the reading (issue 45)'
          status: not run
    4.13-s2-learns/sb3:
      s = 2 final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    4.14-peer-balance:
      project - SB3 distance over the last 5 s:
        design_min: 2
        first_seed: 3
        n: 5
        pilot:
          date: '2026-12-24'
          seeds: 0
          source: none of SB3's output-based runs had finished (issue 45); seeds 3-7 like 4.8-peer-balance
          status: not run
        why: 'declared beside 4.8-peer-balance: read on seeds 3-7, which the 4.14 shares (n = 8) run anyway'
    4.14-response-settles:
      share of seeds settled:
        design_min: 8
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          seeds: 3
          source: results/reference/quick
          status: does not hold
    4.14-response-settles/2000ep:
      share of seeds settled:
        design_min: 8
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          seeds: 3
          source: results/reference/quick
          status: does not hold
    4.14-response-settles/sb3:
      share of seeds settled:
        design_min: 8
        n: 8
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    4.15-s3-learns:
      s = 3 final:
        capped: 23 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: holds
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -7.635378
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 23
    4.16-response-settles:
      share of seeds settled:
        design_min: 8
        leaning: holds
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 8
    4.7-extended-learns:
      extended - latest no delays:
        design_min: 2
        leaning: does not hold
        n: 7
        pilot:
          date: '2026-12-23'
          estimate: -2.183773
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 7
    4.7-extended-learns/2000ep:
      extended - latest no delays:
        capped: 67 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -1.122472
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 67
    4.7-extended-learns/sb3:
      extended - latest no delays:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    4.7-peer-parity:
      project DDPG - SB3 DDPG final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    4.7-peer-parity/critic-scaled:
      critic-scaled DDPG - SB3 DDPG final:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-24'
          seeds: 0
          source: 'none: declared before any run of chapter4-pendulum-extended-factors (issue 45)'
          status: not run
    4.8-peer-balance:
      project - SB3 distance over the last 5 s:
        design_min: 2
        first_seed: 3
        n: 5
        pilot:
          date: '2026-12-24'
          estimate: 6.588425
          seeds: 2
          source: 'results/reference/quick (project seeds 0-2, SB3 seeds 0-1; not read: the confirmation reads seeds
            3-7)'
          status: does not hold
        why: 'declared after its pilot was seen: read on seeds 3-7 only, which the 4.8 shares (n = 8) run anyway'
    4.8-response-settles:
      share of seeds settled:
        design_min: 8
        n: 8
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          seeds: 3
          source: results/reference/quick
          status: does not hold
    4.8-response-settles/2000ep:
      share of seeds settled:
        design_min: 8
        leaning: does not hold
        n: 17
        pilot:
          date: '2026-12-23'
          estimate: 0.333333
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 17
    4.8-response-settles/sb3:
      share of seeds settled:
        design_min: 8
        n: 8
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    5.13-sac-peer-parity:
      project SAC - SB3 SAC success:
        design_min: 2
        n: 3
        pilot:
          date: '2026-12-23'
          seeds: 0
          source: 'none: declared before any peer run (issue 45)'
          status: not run
    5.13-tau-flat:
      SAC tau-MDP highest success:
        design_min: 2
        leaning: does not hold
        n: 13
        pilot:
          date: '2026-12-23'
          estimate: 0.536667
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 13
      TD3 tau-MDP highest success:
        design_min: 2
        leaning: holds
        n: 5
        pilot:
          date: '2026-12-23'
          estimate: 0.253333
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 5
    5.13-taud-above-tau:
      SAC tau-d - tau:
        design_min: 2
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 0.714667
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    5.13-td3-at-or-above-sac:
      TD3 - SAC success:
        capped: 38 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -0.036667
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 38
    6.10-case2-near:
      'Case 2 final STL return: share of seeds >= 30.00':
        capped: 69 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 4
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.333333
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 69
    6.10-case2-sooner:
      Case 1 - Case 2 first step:
        design_min: 2
        leaning: holds
        n: 15
        pilot:
          date: '2026-12-23'
          estimate: 110000.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 15
    6.11-success-follows:
      Pearson r per run:
        design_min: 2
        leaning: holds
        n: 3
        pilot:
          date: '2026-12-23'
          estimate: 0.932507
          seeds: 2
          source: results/reference/quick
          status: undecided
        power_n: 3
    6.12-without-flat:
      'without: STL final - first':
        capped: 170 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 15.937144
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 170
    6.13-fine-tuning-improves-reward:
      SAC-Lagrangian final reward - at K_pre:
        design_min: 2
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 38.844023
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    6.14-ddpg-below:
      'DDPG-Lagrangian final STL return: share of seeds < -40.00':
        design_min: 4
        leaning: holds
        n: 4
        pilot:
          date: '2026-12-23'
          estimate: 1.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 4
    6.14-td3-sac-above:
      SAC-Lagrangian final STL return:
        capped: 33 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -40.564785
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 33
    6.5-case1-trades-reward:
      STL final - first:
        capped: 26 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -0.000422
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 26
      reward final - first:
        capped: 84 seeds would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: holds
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: -4.132455
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 84
    6.5-pid-responsive:
      case1 PID - gradient first step:
        design_min: 2
        leaning: holds
        n: 10
        pilot:
          date: '2026-12-23'
          estimate: -83333.333333
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 10
      case1 log peak kappa PID - gradient:
        design_min: 2
        leaning: does not hold
        n: 5
        pilot:
          date: '2026-12-23'
          estimate: 0.976087
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 5
      case2 PID - gradient first step:
        capped: no seed count up to 1000 would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: holds
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.0
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: null
      case2 log peak kappa PID - gradient:
        capped: no seed count up to 1000 would decide at the pilot's mean and spread; registered at the cap 20
        design_min: 2
        leaning: does not hold
        n: 20
        pilot:
          date: '2026-12-23'
          estimate: 0.005526
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: null
    6.7-case1-kappa-larger:
      log kappa Case 1 - Case 2:
        design_min: 2
        leaning: does not hold
        n: 7
        pilot:
          date: '2026-12-23'
          estimate: 0.466638
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 7
    6.8-success-follows:
      Pearson r per run:
        design_min: 2
        leaning: holds
        n: 11
        pilot:
          date: '2026-12-23'
          estimate: 0.746536
          seeds: 3
          source: results/reference/quick
          status: undecided
        power_n: 11
