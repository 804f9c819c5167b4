# Every experiment of ctlrl. The base of each entry is the dissertation's setting (profile
# `paper`); `profiles` override sizes only; `variants` are the curves or panels a figure compares.
# Validate and inspect with `ctlrl list` and `ctlrl show NAME --profile P`.
version: 1
experiments:
  chapter3-lqr:
    description: >-
      Classical baseline for Chapter 3 (beyond the dissertation): LQR on (3.14) linearised at
      the origin with the weights of (3.2), saturated to [-1, 1], score (3.15) from (pi, 0) on
      every system of Xi_plot
    label: LQR
    figures: [lqr, '3.4', '3.6', '3.9']
    system:
      name: xi-pendulum
      params: {x0: [pi, 0]}
    agent:
      algo: lqr
      params: {design: [0.5, 27.5]}
    protocol: {steps: 1000, checkpoint_every: 100}
    grid:
      xi1: {start: 0.05, stop: 0.95, num: 10}
      xi2: {start: 5.5, stop: 49.5, num: 45}
    seeds: [0]
    variants:
      nominal: {label: "LQR designed on xi = (0.5, 27.5)", agent: {params: {design: [0.5, 27.5]}}}
      matched: {label: "LQR designed on each system's xi", agent: {params: {design: matched}}}
    profiles:
      smoke:
        grid: {xi1: {num: 3}, xi2: {num: 10}}
      quick: {}

  chapter3-pretrain: &pretrain
    description: >-
      Stage 1 of Chapter 3: NAF (2.19)-(2.22) on each of the 8 virtual systems xi(1..8), episodes
      of 300 steps from (pi, 0) that also end when |x2| > 15, gradients clipped at norm 1, the
      per-system learning rates of Sec. 3.3; later Chapter 3 experiments load the trained
      networks by variant name
    label: "project's, text's loss"
    figures: ['3.3', '3.4', stage1]  # the panels name each basis by its virtual system's xi
    system:
      name: xi-pendulum
      params: {x0: [pi, 0], episode_steps: 300, x2_limit: 15.0}
    agent:
      algo: naf
      params: {hidden: [128, 128, 128, 128], batch_size: 128, replay_capacity: 1000000, tau: 0.005,
               gamma: 0.99, noise: ou, noise_theta: 0.15, noise_sigma: 0.3, grad_clip: 1.0}
    protocol: {steps: 30000, eval_every: 5000, eval_episodes: 1, eval_x0: [pi, 0], eval_steps: 1000,
               checkpoint_every: 10000}
    seeds: [0, 1, 2]  # the stage-1 seeds of the `reproduced` source (claims/chapter3.py)
    variants:
      v1: {system: {params: {xi1: 0.0, xi2: 5.0}}, agent: {params: {lr: 5.0e-4}}}
      v2: {system: {params: {xi1: 1.0, xi2: 5.0}}, agent: {params: {lr: 5.0e-5}}}
      v3: {system: {params: {xi1: 0.0, xi2: 50.0}}, agent: {params: {lr: 1.0e-4}}}
      v4: {system: {params: {xi1: 1.0, xi2: 50.0}}, agent: {params: {lr: 1.0e-4}}}
      v5: {system: {params: {xi1: 0.4, xi2: 16.0}}, agent: {params: {lr: 5.0e-5}}}
      v6: {system: {params: {xi1: 0.6, xi2: 16.0}}, agent: {params: {lr: 5.0e-5}}}
      v7: {system: {params: {xi1: 0.4, xi2: 32.0}}, agent: {params: {lr: 1.0e-4}}}
      v8: {system: {params: {xi1: 0.6, xi2: 32.0}}, agent: {params: {lr: 1.0e-4}}}
    profiles:
      smoke: {protocol: {steps: 600, eval_every: 300, checkpoint_every: 300}, seeds: [0]}  # 1-2 run as the selection's candidates
      quick: {protocol: {steps: 30000}}

  chapter3-pretrain-l2:
    <<: *pretrain
    description: >-
      Stage 1 as chapter3-pretrain, seeds 0-2, with an L2 penalty 0.01 on mu's pre-activation (the
      project's, beyond the text: agents/naf.py), to test whether mu saturating at +-1 on some seeds
      is the pre-activation running away under Adam; not a stage-2 source (Fig. stage1 only)
    label: "project's + L2 on mu's pre-activation"
    figures: [stage1]
    agent:
      algo: naf
      params: {hidden: [128, 128, 128, 128], batch_size: 128, replay_capacity: 1000000, tau: 0.005,
               gamma: 0.99, noise: ou, noise_theta: 0.15, noise_sigma: 0.3, grad_clip: 1.0, mu_penalty: 0.01}
    seeds: [0, 1, 2]
    profiles:
      smoke: {protocol: {steps: 600, eval_every: 300, checkpoint_every: 300}, seeds: [0]}
      quick: {protocol: {steps: 30000}}

  chapter3-pretrain-l2-spread:
    <<: *pretrain
    description: >-
      Stage 1 as chapter3-pretrain-l2 (L2 0.01 on mu's pre-activation, seeds 0-2) with episodes that
      start at x1 ~ U(-pi, pi), x2 ~ U(-2, 2) instead of (pi, 0), and 40000 interactions (the text's
      upper end): whether v2's missing swing-up is an exploration gap (the project's; Fig. stage1)
    label: "project's + L2 + spread starts"
    figures: [stage1]
    system:
      name: xi-pendulum
      params: {x0: [pi, 0], episode_steps: 300, x2_limit: 15.0, x0_spread: [pi, 2.0]}
    agent:
      algo: naf
      params: {hidden: [128, 128, 128, 128], batch_size: 128, replay_capacity: 1000000, tau: 0.005,
               gamma: 0.99, noise: ou, noise_theta: 0.15, noise_sigma: 0.3, grad_clip: 1.0, mu_penalty: 0.01}
    protocol: {steps: 40000, eval_every: 5000, eval_episodes: 1, eval_x0: [pi, 0], eval_steps: 1000,
               checkpoint_every: 10000}
    seeds: [0, 1, 2]
    profiles:
      smoke: {protocol: {steps: 600, eval_every: 300, checkpoint_every: 300}, seeds: [0]}
      quick: {protocol: {steps: 40000}}

  chapter3-pretrain-selected: &selected
    description: >-
      Stage 1 with selection (the project's choice; the text gives no rule): for each virtual system
      xi(j), of chapter3-pretrain's seeds 0, 1, 2 the network whose greedy policy scores best (3.15) on
      xi(j) from (pi, 0) is kept; every candidate's score and the chosen seed are stored
    label: project's, best of 3
    figures: ['3.3', '3.4']  # the panels name each basis by its virtual system's xi
    system: {name: xi-pendulum, params: {x0: [pi, 0]}}
    agent: {algo: naf-select, params: {pretrained: v1}}
    protocol: {steps: 1000}
    seeds: [0, 1, 2, 3]  # seed s: the selection among candidates 3s .. 3s + 2 (algorithms/chapter3.py SelectedNAFAlgorithm.candidate_seeds)
    profiles:
      smoke: {seeds: [0]}
    variants:
      v1: {system: {params: {xi1: 0.0, xi2: 5.0}}, agent: {params: {pretrained: v1}}}
      v2: {system: {params: {xi1: 1.0, xi2: 5.0}}, agent: {params: {pretrained: v2}}}
      v3: {system: {params: {xi1: 0.0, xi2: 50.0}}, agent: {params: {pretrained: v3}}}
      v4: {system: {params: {xi1: 1.0, xi2: 50.0}}, agent: {params: {pretrained: v4}}}
      v5: {system: {params: {xi1: 0.4, xi2: 16.0}}, agent: {params: {pretrained: v5}}}
      v6: {system: {params: {xi1: 0.6, xi2: 16.0}}, agent: {params: {pretrained: v6}}}
      v7: {system: {params: {xi1: 0.4, xi2: 32.0}}, agent: {params: {pretrained: v7}}}
      v8: {system: {params: {xi1: 0.6, xi2: 32.0}}, agent: {params: {pretrained: v8}}}

  chapter3-pretrain-spread-selected:
    <<: *selected
    description: >-
      Stage 1 with selection over the project's revised pre-training: for each virtual system xi(j), of
      chapter3-pretrain-l2-spread's seeds 0, 1, 2 (L2 0.01 on mu's pre-activation, spread starts, 40000
      steps) the network whose greedy policy scores best (3.15) on xi(j) from (pi, 0) is kept; every
      candidate's score and the chosen seed are stored
    label: "project's + L2 + spread, best of 3"
    agent: {algo: naf-select, params: {pretrained: v1, pretrain: chapter3-pretrain-l2-spread}}
    profiles:
      smoke: {agent: {params: {candidates: [0]}}, seeds: [0]}  # one candidate: chapter3-pretrain-l2-spread runs seed 0 at smoke

  chapter3-authors:
    description: >-
      Stage 1 from the authors' published networks theta_Q1..Q8 (pondbooks/CDQL_with_Sim,
      weight_DNN/, MIT licence; ctlrl/data/authors_ch3/SOURCE.md), SHA-256 checked, converted into
      the project's NAF layout and scored (3.15) on their own virtual system; no training
    label: authors' networks
    figures: ['3.3', '3.4']  # the panels name each basis by its virtual system's xi
    system: {name: xi-pendulum, params: {x0: [pi, 0]}}
    agent: {algo: naf-published, params: {file: weight_1.pth}}
    protocol: {steps: 1000}
    seeds: [0]
    variants:
      v1: {system: {params: {xi1: 0.0, xi2: 5.0}}, agent: {params: {file: weight_1.pth}}}
      v2: {system: {params: {xi1: 1.0, xi2: 5.0}}, agent: {params: {file: weight_2.pth}}}
      v3: {system: {params: {xi1: 0.0, xi2: 50.0}}, agent: {params: {file: weight_3.pth}}}
      v4: {system: {params: {xi1: 1.0, xi2: 50.0}}, agent: {params: {file: weight_4.pth}}}
      v5: {system: {params: {xi1: 0.4, xi2: 16.0}}, agent: {params: {file: weight_5.pth}}}
      v6: {system: {params: {xi1: 0.6, xi2: 16.0}}, agent: {params: {file: weight_6.pth}}}
      v7: {system: {params: {xi1: 0.4, xi2: 32.0}}, agent: {params: {file: weight_7.pth}}}
      v8: {system: {params: {xi1: 0.6, xi2: 32.0}}, agent: {params: {file: weight_8.pth}}}

  chapter3-policy-maps:
    description: The 8 pre-trained greedy policies mu_j*(x) over the state plane (Fig. 3.3)
    figures: ['3.3']
    system: {name: xi-pendulum}
    agent: {algo: naf-policy-map, params: {basis: [v1, v2, v3, v4, v5, v6, v7, v8]}}
    protocol: {}
    seeds: [0]
    variants: &stage1
      reproduced: {label: project's stage 1}  # stage1 defaults to reproduced
      authors: {label: authors' networks, agent: {params: {stage1: authors}}}
      selected: {label: "project's, best of 3", agent: {params: {stage1: selected}}}
      spread: {label: "project's + L2 + spread, best of 3", agent: {params: {stage1: spread}}}
      # The trained sources on stage-1 seeds 1-3 (a selection's seed: its own disjoint candidates): the
      # claims read a source over its 4 stage-1 seeds (claims/chapter3.py: 4 agreeing seeds are the fewest
      # a verdict of no spread can rest on, claims/rule.py); no figure, not at smoke.
      reproduced-s1: &s1 {figures: [], agent: {params: {stage1_seed: 1}}, profiles: {smoke: {seeds: []}}}
      reproduced-s2: &s2 {figures: [], agent: {params: {stage1_seed: 2}}, profiles: {smoke: {seeds: []}}}
      reproduced-s3: &s3 {figures: [], agent: {params: {stage1_seed: 3}}, profiles: {smoke: {seeds: []}}}
      selected-s1: {<<: *s1, agent: {params: {stage1: selected, stage1_seed: 1}}}
      selected-s2: {<<: *s2, agent: {params: {stage1: selected, stage1_seed: 2}}}
      selected-s3: {<<: *s3, agent: {params: {stage1: selected, stage1_seed: 3}}}
      spread-s1: {<<: *s1, agent: {params: {stage1: spread, stage1_seed: 1}}}
      spread-s2: {<<: *s2, agent: {params: {stage1: spread, stage1_seed: 2}}}
      spread-s3: {<<: *s3, agent: {params: {stage1: spread, stage1_seed: 3}}}
    profiles:
      smoke: {agent: {params: {resolution: 11}}}

  chapter3-grid: &xi_grid
    description: Score (3.15) of each pre-trained policy mu_j* on all 450 systems of Xi_plot (Fig. 3.4)
    figures: ['3.4']
    system: {name: xi-pendulum, params: {x0: [pi, 0]}}
    agent: {algo: naf-score, params: {basis: [v1, v2, v3, v4, v5, v6, v7, v8]}}
    protocol: {steps: 1000}
    grid:
      xi1: {start: 0.05, stop: 0.95, num: 10}
      xi2: {start: 5.5, stop: 49.5, num: 45}
    seeds: [0]
    variants: *stage1
    profiles:
      smoke: {grid: {xi1: {num: 3}, xi2: {num: 5}}}

  chapter3-case1: &stage2
    <<: *xi_grid
    description: "Stage 2 (Algorithm 1) online on every system of Xi_plot, basis {Q1, Q2, Q3, Q4} (Table 3.1 case 1)"
    label: case 1
    figures: ['3.6']
    agent: {algo: linear-q, params: {basis: [v1, v2, v3, v4]}}
    protocol: {steps: 1000}
    seeds: 3  # noise seeds per system (the dissertation shows one run): a verdict needs a spread (claims/rule.py)
    variants: &stage2_variants
      <<: *stage1
      # stage-1 seed 0 of the trained sources keeps the one noise seed stored with it: its networks were
      # trained on an Intel Xeon, which other CPUs cannot remake bit for bit, and noise seeds 1-2 on a
      # network trained again elsewhere would mix two networks under one run id (docs/choices.md)
      reproduced: {label: project's stage 1, seeds: [0]}
      selected: {label: "project's, best of 3", agent: {params: {stage1: selected}}, seeds: [0]}
      spread: {label: "project's + L2 + spread, best of 3", agent: {params: {stage1: spread}}, seeds: [0]}
      # the authors' networks are one stage 1: its noise seeds are the spread, and 4 agreeing ones are the
      # fewest a verdict of no spread rests on (claims/rule.py); the trained sources read 4 stage-1 seeds
      authors: {label: authors' networks, agent: {params: {stage1: authors}}, seeds: 4}
    profiles:
      smoke: {grid: {xi1: {num: 3}, xi2: {num: 5}}, seeds: 1}
  chapter3-case2:
    <<: *stage2
    description: "Stage 2 on Xi_plot, basis {Q5, Q6, Q7, Q8} (Table 3.1 case 2)"
    label: case 2
    agent: {algo: linear-q, params: {basis: [v5, v6, v7, v8]}}
  chapter3-case3:
    <<: *stage2
    description: "Stage 2 on Xi_plot, basis {Q1, Q6, Q7, Q8} (Table 3.1 case 3)"
    label: case 3
    agent: {algo: linear-q, params: {basis: [v1, v6, v7, v8]}}
  chapter3-case4:
    <<: *stage2
    description: "Stage 2 on Xi_plot, basis {Q5, Q2, Q7, Q8} (Table 3.1 case 4)"
    label: case 4
    agent: {algo: linear-q, params: {basis: [v5, v2, v7, v8]}}
  chapter3-case5:
    <<: *stage2
    description: "Stage 2 on Xi_plot, basis {Q1, Q2, Q7, Q8} (Table 3.1 case 5)"
    label: case 5
    agent: {algo: linear-q, params: {basis: [v1, v2, v7, v8]}}
  chapter3-set-q12:
    <<: *stage2
    description: "Stage 2 on Xi_plot, basis {Q1, Q2} (Fig. 3.9a)"
    label: "{Q1, Q2}"
    figures: ['3.9']
    agent: {algo: linear-q, params: {basis: [v1, v2]}}
  chapter3-set-q124:
    <<: *stage2
    description: "Stage 2 on Xi_plot, basis {Q1, Q2, Q4} (Fig. 3.9b)"
    label: "{Q1, Q2, Q4}"
    figures: ['3.9']
    agent: {algo: linear-q, params: {basis: [v1, v2, v4]}}
  chapter3-set-all8:
    <<: *stage2
    description: "Stage 2 on Xi_plot, all 8 basis functions (Fig. 3.9c)"
    label: all 8
    figures: ['3.9']
    agent: {algo: linear-q, params: {basis: [v1, v2, v3, v4, v5, v6, v7, v8]}}
    variants:
      <<: *stage2_variants
      # 8 noise seeds registered for 3.9c on the authors' networks (claims/registered.yaml)
      authors: {label: authors' networks, agent: {params: {stage1: authors}}, seeds: 8}
  chapter3-all8-noise-seeds:
    <<: *stage2
    description: >-
      Beyond the dissertation: all 8 basis functions at (0.05, 5.5) and (0.95, 5.5) over 10 noise
      seeds, per stage-1 source: how much the one-seed-per-system grid of Fig. 3.9c turns on the seed
    label: all 8, 10 noise seeds
    figures: []
    agent: {algo: linear-q, params: {basis: [v1, v2, v3, v4, v5, v6, v7, v8]}}
    grid: {xi1: [0.05, 0.95], xi2: [5.5]}
    seeds: 10
    variants: *stage1  # 10 noise seeds for every source, the authors' too
    profiles:
      smoke: {seeds: 2}
      quick: {}

  chapter3-response:
    description: "Time response and w_j(k) of stage 2 at xi = (0.95, 5.5): case 1 (Fig. 3.7) and case 2 (Fig. 3.8)"
    figures: ['3.7', '3.8']
    system: {name: xi-pendulum, params: {xi1: 0.95, xi2: 5.5, x0: [pi, 0]}}
    agent: {algo: linear-q, params: {basis: [v1, v2, v3, v4]}}
    protocol: {steps: 1000, trace: true}
    seeds: 3  # noise seeds (the dissertation shows one run): a verdict needs a spread (claims/rule.py)
    profiles: {smoke: {seeds: 1}}
    variants:
      # stage-1 seed 0 of the trained sources: the one noise seed stored with its Xeon-trained networks
      case1: {figures: ['3.7'], label: project's stage 1, agent: {params: {basis: [v1, v2, v3, v4]}}, seeds: [0]}
      case2: {figures: ['3.8'], label: project's stage 1, agent: {params: {basis: [v5, v6, v7, v8]}}, seeds: [0]}
      case1-authors: {figures: ['3.7'], label: authors' networks, seeds: 4,
                      agent: {params: {basis: [v1, v2, v3, v4], stage1: authors}}}
      case2-authors: {figures: ['3.8'], label: authors' networks, seeds: 4,
                      agent: {params: {basis: [v5, v6, v7, v8], stage1: authors}}}
      case1-selected: {figures: ['3.7'], label: "project's, best of 3", seeds: [0],
                       agent: {params: {basis: [v1, v2, v3, v4], stage1: selected}}}
      case2-selected: {figures: ['3.8'], label: "project's, best of 3", seeds: [0],
                       agent: {params: {basis: [v5, v6, v7, v8], stage1: selected}}}
      case1-spread: {figures: ['3.7'], label: "project's + L2 + spread, best of 3", seeds: [0],
                     agent: {params: {basis: [v1, v2, v3, v4], stage1: spread}}}
      case2-spread: {figures: ['3.8'], label: "project's + L2 + spread, best of 3", seeds: [0],
                     agent: {params: {basis: [v5, v6, v7, v8], stage1: spread}}}
      # stage-1 seeds 1-3 of the trained sources (no figure, not at smoke)
      case1-s1: {<<: *s1, agent: {params: {basis: [v1, v2, v3, v4], stage1_seed: 1}}}
      case1-s2: {<<: *s2, agent: {params: {basis: [v1, v2, v3, v4], stage1_seed: 2}}}
      case1-s3: {<<: *s3, agent: {params: {basis: [v1, v2, v3, v4], stage1_seed: 3}}}
      case1-selected-s1: {<<: *s1, agent: {params: {basis: [v1, v2, v3, v4], stage1: selected, stage1_seed: 1}}}
      case1-selected-s2: {<<: *s2, agent: {params: {basis: [v1, v2, v3, v4], stage1: selected, stage1_seed: 2}}}
      case1-selected-s3: {<<: *s3, agent: {params: {basis: [v1, v2, v3, v4], stage1: selected, stage1_seed: 3}}}
      case1-spread-s1: {<<: *s1, agent: {params: {basis: [v1, v2, v3, v4], stage1: spread, stage1_seed: 1}}}
      case1-spread-s2: {<<: *s2, agent: {params: {basis: [v1, v2, v3, v4], stage1: spread, stage1_seed: 2}}}
      case1-spread-s3: {<<: *s3, agent: {params: {basis: [v1, v2, v3, v4], stage1: spread, stage1_seed: 3}}}
      case2-s1: {<<: *s1, agent: {params: {basis: [v5, v6, v7, v8], stage1_seed: 1}}}
      case2-s2: {<<: *s2, agent: {params: {basis: [v5, v6, v7, v8], stage1_seed: 2}}}
      case2-s3: {<<: *s3, agent: {params: {basis: [v5, v6, v7, v8], stage1_seed: 3}}}
      case2-selected-s1: {<<: *s1, agent: {params: {basis: [v5, v6, v7, v8], stage1: selected, stage1_seed: 1}}}
      case2-selected-s2: {<<: *s2, agent: {params: {basis: [v5, v6, v7, v8], stage1: selected, stage1_seed: 2}}}
      case2-selected-s3: {<<: *s3, agent: {params: {basis: [v5, v6, v7, v8], stage1: selected, stage1_seed: 3}}}
      case2-spread-s1: {<<: *s1, agent: {params: {basis: [v5, v6, v7, v8], stage1: spread, stage1_seed: 1}}}
      case2-spread-s2: {<<: *s2, agent: {params: {basis: [v5, v6, v7, v8], stage1: spread, stage1_seed: 2}}}
      case2-spread-s3: {<<: *s3, agent: {params: {basis: [v5, v6, v7, v8], stage1: spread, stage1_seed: 3}}}

  chapter3-varying:
    description: >-
      Stage 2 with {Q1, Q2, Q4} on a system whose xi2 moves linearly until k = 200 (xi1 = 1),
      noise 0.1 N(0, 1) redrawn only while ||x|| >= 0.05 and held below (the authors' code):
      rising 5 -> 50 (Fig. 3.10), falling 50 -> 5 (Fig. 3.11), 10 noise seeds
    figures: ['3.10', '3.11']
    system: {name: xi-pendulum, params: {xi1: 1.0, xi2: 5.0, x0: [pi, 0], xi2_ramp: [5.0, 50.0, 200]}}
    agent: {algo: linear-q, params: {basis: [v1, v2, v4], noise: gated-hold}}
    protocol: {steps: 1000, trace: true}
    seeds: 10  # noise seeds: the claims of Figs 3.10/3.11 are shares of them
    variants:
      rising: {figures: ['3.10'], label: project's stage 1, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      falling: {figures: ['3.11'], label: project's stage 1, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      # the authors' networks: 20 noise seeds, registered (claims/registered.yaml: 16 is the fewest whose
      # share can clear 0.8, 16 of 16: Wilson [0.81, 1]; the pilot's 6 of 10 asks more, capped at 20); the
      # trained sources read 4 stage-1 seeds of 10 noise seeds each (claims/chapter3.py)
      rising-authors: {figures: ['3.10'], label: authors' networks, agent: {params: {stage1: authors}}, seeds: 20,
                       system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      falling-authors: {figures: ['3.11'], label: authors' networks, agent: {params: {stage1: authors}}, seeds: 20,
                        system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      # beyond the figure: 3.11's run with the text's noise (none below the gate), to show how much the
      # knife-edge "returns below 0.05" turns on the held noise of the authors' scripts
      falling-authors-gated: {label: "authors' networks, the text's gated noise", figures: [],
                              agent: {params: {stage1: authors, noise: gated}},
                              system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      rising-selected: {figures: ['3.10'], label: "project's, best of 3",
                        agent: {params: {stage1: selected}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      falling-selected: {figures: ['3.11'], label: "project's, best of 3",
                         agent: {params: {stage1: selected}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      rising-spread: {figures: ['3.10'], label: "project's + L2 + spread, best of 3",
                      agent: {params: {stage1: spread}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      falling-spread: {figures: ['3.11'], label: "project's + L2 + spread, best of 3",
                       agent: {params: {stage1: spread}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      # stage-1 seeds 1-3 of the trained sources (no figure, not at smoke)
      rising-s1: {<<: *s1, agent: {params: {stage1_seed: 1}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-s2: {<<: *s2, agent: {params: {stage1_seed: 2}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-s3: {<<: *s3, agent: {params: {stage1_seed: 3}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-selected-s1: {<<: *s1, agent: {params: {stage1: selected, stage1_seed: 1}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-selected-s2: {<<: *s2, agent: {params: {stage1: selected, stage1_seed: 2}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-selected-s3: {<<: *s3, agent: {params: {stage1: selected, stage1_seed: 3}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-spread-s1: {<<: *s1, agent: {params: {stage1: spread, stage1_seed: 1}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-spread-s2: {<<: *s2, agent: {params: {stage1: spread, stage1_seed: 2}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      rising-spread-s3: {<<: *s3, agent: {params: {stage1: spread, stage1_seed: 3}}, system: {params: {xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}}
      falling-s1: {<<: *s1, agent: {params: {stage1_seed: 1}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-s2: {<<: *s2, agent: {params: {stage1_seed: 2}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-s3: {<<: *s3, agent: {params: {stage1_seed: 3}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-selected-s1: {<<: *s1, agent: {params: {stage1: selected, stage1_seed: 1}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-selected-s2: {<<: *s2, agent: {params: {stage1: selected, stage1_seed: 2}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-selected-s3: {<<: *s3, agent: {params: {stage1: selected, stage1_seed: 3}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-spread-s1: {<<: *s1, agent: {params: {stage1: spread, stage1_seed: 1}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-spread-s2: {<<: *s2, agent: {params: {stage1: spread, stage1_seed: 2}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
      falling-spread-s3: {<<: *s3, agent: {params: {stage1: spread, stage1_seed: 3}}, system: {params: {xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}}
    profiles:
      smoke: {seeds: 2, protocol: {steps: 300}}  # 40 runs of 1000 steps were a third of `ctlrl check`

  chapter3-plain-naf:
    description: >-
      Standard NAF learning online on the real system for 1000 steps (Sec. 3.3.3): from random
      weights at xi = (0.95, 5.5) (Fig. 3.12), from theta_Q2 with xi2 rising (Fig. 3.13), from
      theta_Q4 with xi2 falling (Fig. 3.14)
    figures: ['3.12', '3.13', '3.14']
    system: {name: xi-pendulum, params: {xi1: 0.95, xi2: 5.5, x0: [pi, 0]}}
    agent: {algo: naf-online, params: {lr: 5.0e-5, batch_size: 128, grad_clip: 1.0}}
    protocol: {steps: 1000, trace: true}
    seeds: [0]
    variants:
      scratch: {figures: ['3.12'], agent: {params: {init_from: "", noise: decay}}, seeds: 4,
                profiles: {smoke: {seeds: [0]}}}  # no stage 1: its seeds are the spread 3.12 reads
      rising:
        figures: ['3.13']
        label: project's stage 1
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated}}
      falling:
        figures: ['3.14']
        label: project's stage 1
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated}}
      rising-authors:  # one stage 1: 4 noise seeds are its units (registered), seed 0 alone at smoke
        figures: ['3.13']
        label: authors' networks
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: authors}}
        seeds: 4
        profiles: {smoke: {seeds: [0]}}
      falling-authors:
        figures: ['3.14']
        label: authors' networks
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: authors}}
        seeds: 4
        profiles: {smoke: {seeds: [0]}}
      rising-selected:
        figures: ['3.13']
        label: project's, best of 3
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: selected}}
      falling-selected:
        figures: ['3.14']
        label: project's, best of 3
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: selected}}
      rising-spread:
        figures: ['3.13']
        label: "project's + L2 + spread, best of 3"
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: spread}}
      falling-spread:
        figures: ['3.14']
        label: "project's + L2 + spread, best of 3"
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: spread}}
      # stage-1 seeds 1-3 of the trained sources (no figure, not at smoke)
      rising-s1:
        <<: *s1
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1_seed: 1}}
      rising-s2:
        <<: *s2
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1_seed: 2}}
      rising-s3:
        <<: *s3
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1_seed: 3}}
      rising-selected-s1:
        <<: *s1
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: selected, stage1_seed: 1}}
      rising-selected-s2:
        <<: *s2
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: selected, stage1_seed: 2}}
      rising-selected-s3:
        <<: *s3
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: selected, stage1_seed: 3}}
      rising-spread-s1:
        <<: *s1
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: spread, stage1_seed: 1}}
      rising-spread-s2:
        <<: *s2
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: spread, stage1_seed: 2}}
      rising-spread-s3:
        <<: *s3
        system: {params: {xi1: 1.0, xi2: 5.0, xi2_ramp: [5.0, 50.0, 200]}}
        agent: {params: {init_from: v2, noise: gated, stage1: spread, stage1_seed: 3}}
      falling-s1:
        <<: *s1
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1_seed: 1}}
      falling-s2:
        <<: *s2
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1_seed: 2}}
      falling-s3:
        <<: *s3
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1_seed: 3}}
      falling-selected-s1:
        <<: *s1
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: selected, stage1_seed: 1}}
      falling-selected-s2:
        <<: *s2
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: selected, stage1_seed: 2}}
      falling-selected-s3:
        <<: *s3
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: selected, stage1_seed: 3}}
      falling-spread-s1:
        <<: *s1
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: spread, stage1_seed: 1}}
      falling-spread-s2:
        <<: *s2
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: spread, stage1_seed: 2}}
      falling-spread-s3:
        <<: *s3
        system: {params: {xi1: 1.0, xi2: 50.0, xi2_ramp: [50.0, 5.0, 200]}}
        agent: {params: {init_from: v4, noise: gated, stage1: spread, stage1_seed: 3}}

  # Chapter 4: DDPG (Algorithm 2) controlling a plant over a network with random delays. Episodes of
  # 400 steps (t in [0, 25], Delta = 2^-4) from random initial states; after every episode the learning
  # curve point: the average reward of the deterministic policy from [pi, 0] / [9, -9, 18] under the same
  # delay process. The text gives no episode count: 1000 episodes (4e5 steps) for every experiment, at
  # every profile but smoke (the noise schedules (4.9)/(4.10) count episodes), updates from the first
  # full mini-batch on, one per step, no random warm-up (README: reading the text).
  chapter4-pendulum-latest: &ch4p
    description: >-
      Pendulum (4.7) over the network, the latest observed state x_k only, reward (4.11): no delays vs
      random delays tau_sc, tau_ca ~ U(3 Delta, 5 Delta) (Fig. 4.6)
    label: latest state x_k
    figures: ['4.6']
    system:
      name: ncs-pendulum
      params: {state: latest, tau: 10, s: 0, delays: true, episode_steps: 400}
    agent:
      algo: ddpg
      params: &ddpg-pendulum {hidden: [128, 128], batch_size: 128, replay_capacity: 1000000, actor_lr: 1.0e-4, critic_lr: 1.0e-3,
               tau: 0.001, gamma: 0.99, noise: ou-4.9, noise_theta: 0.15, noise_sigma: 0.3}
    protocol: {steps: 400000, eval_every: 400, eval_episodes: 1, eval_x0: [pi, 0], checkpoint_every: 20000,
               record_trajectories: 1}
    seeds: 10
    variants:
      no-delay: {label: no delays, system: {params: {delays: false}}}
      delays: {label: random delays, system: {params: {delays: true}}}
    profiles:
      smoke: {protocol: {steps: 800, eval_every: 400, checkpoint_every: 400}, seeds: 1}
      quick: {seeds: 3}
  chapter4-pendulum-extended: &ch4ext
    <<: *ch4p
    description: >-
      Pendulum under random delays with the extended state (4.5) z_k = [x_k, a_{k-1}..a_{k-10}], reward
      (4.12); learning curve and the time response of the learned policy from [pi, 0] (Figs 4.7, 4.8)
    label: extended state z_k, tau = 10
    figures: ['4.7', '4.8', '4.7-peer', '4.8-peer']
    system:
      name: ncs-pendulum
      params: {state: extended, tau: 10, s: 0, delays: true, episode_steps: 400}
    variants: {}
  chapter4-pendulum-tau:
    <<: *ch4p
    description: >-
      Pendulum under random delays, extended state with tau = 4, 6, 8, 16 past actions, reward (4.15);
      tau = 10 is chapter4-pendulum-extended's run, copied (Fig. 4.12)
    label: DDPG
    figures: ['4.12', '4.12-algorithms']
    system:
      name: ncs-pendulum
      params: {state: extended, tau: 10, s: 0, delays: true, episode_steps: 400}
    variants: &ch4tau
      tau4: {label: tau = 4, system: {params: {tau: 4}}}
      tau6: {label: tau = 6, system: {params: {tau: 6}}}
      tau8: {label: tau = 8, system: {params: {tau: 8}}}
      tau10: {label: tau = 10, system: {params: {tau: 10}}}
      tau16: {label: tau = 16, system: {params: {tau: 16}}}
  chapter4-pendulum-output: &ch4out
    <<: *ch4p
    description: >-
      Pendulum under random delays, output-based state (4.6) with y = x1 (4.16): s = 0 vs s = 2 past
      outputs, tau = 10, reward (4.17), 2 x 256 networks; time response for s = 2 (Figs 4.13, 4.14)
    label: output y = x1
    figures: ['4.13']
    system:
      name: ncs-pendulum
      params: {state: output, tau: 10, s: 0, delays: true, episode_steps: 400}
    agent:
      algo: ddpg
      params: &ddpg-output {hidden: [256, 256], batch_size: 128, replay_capacity: 1000000, actor_lr: 1.0e-4, critic_lr: 1.0e-3,
               tau: 0.001, gamma: 0.99, noise: ou-4.9, noise_theta: 0.15, noise_sigma: 0.3}
    variants:
      s0: {label: s = 0, system: {params: {s: 0}}}
      s2: {label: s = 2, figures: ['4.13', '4.14', '4.13-peer', '4.14-peer'], system: {params: {s: 2}}}
  chapter4-pendulum-extended-2000ep:
    <<: *ch4ext
    description: >-
      chapter4-pendulum-extended for 2000 episodes (8e5 steps) instead of 1000: the episode count is the
      project's reading where the text's axis is lost, and the 1000-episode curves still rise; what the
      choice does to 4.7 and 4.8
    label: extended state z_k, tau = 10, 2000 episodes
    figures: []
    protocol: {steps: 800000, eval_every: 400, eval_episodes: 1, eval_x0: [pi, 0], checkpoint_every: 20000,
               record_trajectories: 1}
  chapter4-pendulum-output-readings:
    <<: *ch4out
    description: >-
      chapter4-pendulum-output's s = 2 under the text's other readings of the output-based state (Sec.
      4.3.3; docs/choices.md): y entered as (sin y, cos y) as Sec. 4.3.1 encodes x1, instead of the wrapped
      angle that jumps by 2 pi at the bottom; and s = 2 past actions, the count the prose also gives,
      instead of tau + s. Declared, with their claims' seed counts, before any run (issue 45)
    label: output y = x1, other readings
    figures: ['4.13']
    variants:
      s2-trig: {label: "s = 2, y as (sin y, cos y)", system: {params: {s: 2, output_encoding: trig}}}
      s2-s-actions: {label: "s = 2, s past actions", system: {params: {s: 2, output_actions: s}}}
    profiles:
      smoke: {protocol: {steps: 800, eval_every: 400, checkpoint_every: 400}, seeds: []}
      quick: {seeds: 3}
  chapter4-pendulum-extended-factors:
    <<: *ch4ext
    description: >-
      chapter4-pendulum-extended with one of the project's DDPG choices changed at a time, where
      Stable-Baselines3's DDPG on the same settings learns it faster (issue 45): critic-scaled, the critic
      reads the action divided by its bound (in [-1, 1], as SB3's critic does) instead of in action units,
      the one learner setting the two do not share (docs/choices.md, "The peer learners"). Declared, with
      its claims' seed counts, before any run
    label: DDPG, extended state z_k, tau = 10, one factor changed
    figures: []
    variants:
      critic-scaled: {label: "critic reads a / u_max", agent: {params: {critic_action: scaled}}}
    profiles:
      smoke: {protocol: {steps: 800, eval_every: 400, checkpoint_every: 400}, seeds: []}
      quick: {seeds: 3}
  chapter4-pendulum-output-2000ep:
    <<: *ch4out
    description: >-
      chapter4-pendulum-output for 2000 episodes (8e5 steps) instead of 1000: what the episode count does
      to 4.13 and 4.14
    label: output y = x1, 2000 episodes
    figures: []
    protocol: {steps: 800000, eval_every: 400, eval_episodes: 1, eval_x0: [pi, 0], checkpoint_every: 20000,
               record_trajectories: 1}
    variants:
      s0: {label: s = 0, system: {params: {s: 0}}}
      s2: {label: s = 2, system: {params: {s: 2}}}
  chapter4-lorenz-latest: &ch4l
    <<: *ch4p
    description: >-
      Lorenz (4.8) over the network, the latest observed state [x1, x2, 0.1 x3] only, reward (4.13):
      no delays vs random delays (Fig. 4.9)
    label: latest state x_k
    figures: ['4.9']
    system:
      name: ncs-lorenz
      params: {state: latest, tau: 10, s: 0, delays: true, episode_steps: 400}
    agent:
      algo: ddpg
      params: {hidden: [128, 128], batch_size: 128, replay_capacity: 1000000, actor_lr: 1.0e-5, critic_lr: 1.0e-4,
               tau: 0.001, gamma: 0.99, noise: ou-4.10, noise_theta: 0.15, noise_sigma: 0.3}
    protocol: {steps: 400000, eval_every: 400, eval_episodes: 1, eval_x0: [9, -9, 18], checkpoint_every: 20000,
               record_trajectories: 1}
    variants:
      no-delay: {label: no delays, system: {params: {delays: false}}}
      delays: {label: random delays, system: {params: {delays: true}}}
  chapter4-lorenz-extended:
    <<: *ch4l
    description: >-
      Lorenz under random delays with the extended state z_k = [x_k, a_{k-1}..a_{k-10}], reward (4.14);
      learning curve and the time response from [9, -9, 18] (Figs 4.10, 4.11)
    label: extended state z_k, tau = 10
    figures: ['4.10', '4.11']
    system:
      name: ncs-lorenz
      params: {state: extended, tau: 10, s: 0, delays: true, episode_steps: 400}
    variants: {}
  chapter4-lorenz-output:
    <<: *ch4l
    description: >-
      Lorenz under random delays, output-based state with y = [x1, 0.1 x3] (4.18): s = 0 vs s = 3,
      tau = 10, reward (4.19); time response for s = 3 (Figs 4.15, 4.16)
    label: output y = [x1, 0.1 x3]
    figures: ['4.15']
    system:
      name: ncs-lorenz
      params: {state: output, tau: 10, s: 0, delays: true, episode_steps: 400}
    variants:
      s0: {label: s = 0, system: {params: {s: 0}}}
      s3: {label: s = 3, figures: ['4.15', '4.16'], system: {params: {s: 3}}}
  chapter4-tau-td3:
    <<: *ch4p
    description: >-
      Beyond the dissertation (Remark of Sec. 4.2.3: any off-policy learner fits): the tau study of Fig. 4.12
      with TD3, DDPG's networks, rates, batch, soft update and (4.9) noise, TD3's double Q, target
      smoothing and delayed actor (Fig. 4.12-algorithms)
    label: TD3
    figures: ['4.12-algorithms']
    system:
      name: ncs-pendulum
      params: {state: extended, tau: 10, s: 0, delays: true, episode_steps: 400}
    agent:
      algo: td3
      params: {hidden: [128, 128], batch_size: 128, replay_capacity: 1000000, actor_lr: 1.0e-4, critic_lr: 1.0e-3,
               tau: 0.001, gamma: 0.99, noise: ou-4.9, noise_theta: 0.15, noise_sigma: 0.3, smoothing_sigma: 0.2,
               smoothing_clip: 0.5, policy_delay: 2}
    variants: *ch4tau
  chapter4-tau-sac:
    <<: *ch4p
    description: >-
      Beyond the dissertation: the tau study of Fig. 4.12 with SAC (its own exploration, temperature learned
      towards H0 = -1), DDPG's networks, rates, batch and soft update (Fig. 4.12-algorithms)
    label: SAC
    figures: ['4.12-algorithms']
    system:
      name: ncs-pendulum
      params: {state: extended, tau: 10, s: 0, delays: true, episode_steps: 400}
    agent:
      algo: sac
      params: {hidden: [128, 128], batch_size: 128, replay_capacity: 1000000, actor_lr: 1.0e-4, critic_lr: 1.0e-3,
               alpha_lr: 3.0e-4, tau: 0.001, gamma: 0.99, target_entropy: -1.0, alpha0: 1.0}
    variants: *ch4tau

  chapter5-td3: &ch5
    description: >-
      Recurrence task (5.25) under constant unknown delays d_sc = 3, d_ca = 4 (d = 10), TD3:
      tau-MDP (no past actions in the state) vs tau-d-MDP (Def. 5.2), both pre-processed (Figs 5.12/5.13)
    label: TD3
    figures: ['5.12', '5.13', '5.11']
    system:
      name: stl-robot
      params:
        formula: "G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) & F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))"
        mdp: tau-d
        preprocess: true
        beta: 100.0
        d_sc: 3
        d_ca: 4
        d: 10
    agent:
      algo: td3
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               tau: 0.01, gamma: 0.99, noise: ou, noise_theta: 0.15, noise_sigma: 0.3, smoothing_sigma: 0.2,
               smoothing_clip: 0.5, policy_delay: 2, warmup_steps: 10000}
    protocol: {steps: 600000, eval_every: 10000, eval_episodes: 100, eval_seed: 2023, checkpoint_every: 50000,
               record_trajectories: 4}
    seeds: 10
    variants:
      tau-mdp: {label: tau-MDP (no past actions), figures: ['5.12', '5.13'], system: {params: {mdp: tau}}}
      taud-mdp: {label: tau-d-MDP, system: {params: {mdp: tau-d}}}
    profiles:
      smoke: {protocol: {steps: 3000, eval_every: 1500, eval_episodes: 4, checkpoint_every: 1000, record_trajectories: 1}, seeds: 1,
              agent: {params: {warmup_steps: 500}}}
      quick: {protocol: {steps: 300000, eval_every: 10000, eval_episodes: 100}, seeds: 3}
  chapter5-sac:
    <<: *ch5
    description: Same as chapter5-td3 with SAC (H0 = -2, alpha0 = 1) (Figs 5.12/5.13)
    label: SAC
    variants:
      tau-mdp: {label: tau-MDP (no past actions), figures: ['5.12', '5.13'], system: {params: {mdp: tau}}}
      taud-mdp: {label: tau-d-MDP, figures: ['5.12', '5.13', '5.11', '5.13-peer'], system: {params: {mdp: tau-d}}}
    agent:
      algo: sac
      params: &sac-robot {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               alpha_lr: 3.0e-4, tau: 0.01, gamma: 0.99, target_entropy: -2.0, alpha0: 1.0, warmup_steps: 10000}
  chapter5-preprocess-td3:
    <<: *ch5
    description: tau-d-MDP with TD3, with pre-processing (25 inputs) vs without (320 inputs) (Figs 5.14/5.15)
    label: TD3
    figures: ['5.14', '5.15']
    variants:
      with: {label: with pre-processing, system: {params: {preprocess: true}}}
      without: {label: without pre-processing, system: {params: {preprocess: false}}}
  chapter5-preprocess-sac:
    <<: *ch5
    description: tau-d-MDP with SAC, with vs without pre-processing (Figs 5.14/5.15)
    label: SAC
    figures: ['5.14', '5.15']
    agent:
      algo: sac
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               alpha_lr: 3.0e-4, tau: 0.01, gamma: 0.99, target_entropy: -2.0, alpha0: 1.0, warmup_steps: 10000}
    variants:
      with: {label: with pre-processing, system: {params: {preprocess: true}}}
      without: {label: without pre-processing, system: {params: {preprocess: false}}}
  chapter5-random-delay:
    <<: *ch5
    description: >-
      Sec. 5.6: d_sc = 5 and a random controller-to-actuator delay, P(d_ca = 1..5) = 1/4, 1/2,
      1/8, 1/12, 1/24, stale actions dropped, the latest one held; SAC on the tau-d-MDP (Fig. 5.16)
    label: SAC
    figures: ['5.16']
    system:
      name: stl-robot
      params:
        formula: "G[0,900] (F[0,99] (3.75 <= x <= 5 & 3.75 <= y <= 5) & F[0,99] (3.75 <= x <= 5 & 1.25 <= y <= 2.5))"
        mdp: tau-d
        d_sc: 5
        d_ca: random
        d: 10
    agent:
      algo: sac
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               alpha_lr: 3.0e-4, tau: 0.01, gamma: 0.99, target_entropy: -2.0, alpha0: 1.0, warmup_steps: 10000}
    variants: {}

  # Peers (jobs/peer.py): Stable-Baselines3's learner on the same task, where the project's learner does not
  # reproduce a claim, so that a verdict can say whether the gap is the project's or the text's. Each differs
  # from its experiment in agent.algo only; not run at smoke (one process per seed; tests/test_peer_learners.py
  # runs them small); at quick the 3 seeds the issue registered, at paper the experiment's 10.
  chapter4-pendulum-extended-sb3:
    <<: *ch4ext
    description: >-
      chapter4-pendulum-extended (Figs 4.7, 4.8, and tau = 10 of Fig. 4.12) with Stable-Baselines3's DDPG,
      the same settings mapped onto SB3's (docs/choices.md, "The peer learners")
    label: SB3 DDPG, extended state z_k, tau = 10
    figures: ['4.7-peer', '4.8-peer']
    agent: {algo: sb3-ddpg, params: *ddpg-pendulum}
    profiles: &peer-ch4
      smoke: {protocol: {steps: 800, eval_every: 400, checkpoint_every: 400}, seeds: []}
      quick: {seeds: 3}
  chapter4-pendulum-output-sb3:
    <<: *ch4out
    description: >-
      chapter4-pendulum-output's s = 2 (Figs 4.13, 4.14) with Stable-Baselines3's DDPG, the same settings
      mapped onto SB3's (docs/choices.md, "The peer learners")
    label: SB3 DDPG, output y = x1
    figures: ['4.13-peer', '4.14-peer']
    agent: {algo: sb3-ddpg, params: *ddpg-output}
    variants:
      s2: {label: s = 2, system: {params: {s: 2}}}
    profiles: *peer-ch4
  chapter5-sac-sb3:
    <<: *ch5
    description: >-
      chapter5-sac's tau-d-MDP (Figs 5.12, 5.13) with Stable-Baselines3's SAC, the same settings mapped onto
      SB3's (docs/choices.md, "The peer learners")
    label: SB3 SAC
    figures: ['5.13-peer']
    agent: {algo: sb3-sac, params: *sac-robot}
    variants:
      taud-mdp: {label: tau-d-MDP, system: {params: {mdp: tau-d}}}
    profiles:
      smoke: {protocol: {steps: 3000, eval_every: 1500, eval_episodes: 4, checkpoint_every: 1000, record_trajectories: 1},
              seeds: [], agent: {params: {warmup_steps: 500}}}
      quick: {protocol: {steps: 300000, eval_every: 10000, eval_episodes: 100}, seeds: 3}

  # Chapter 6: the tau-CMDP (Def. 6.1) of the robot (6.21) under Phi1 / Phi2, learned with Lagrangian DRL in
  # two phases (Algorithms 5, 7, 8): K_pre steps on the STL reward alone, then fine-tuning with kappa.
  # K_pre counts environment steps and updates begin after the 1e4 uniformly random steps, so pre-training
  # is K_pre - 1e4 updates (authors' code). Evaluation every 1e4 steps on the same 100 initial states.
  # `quick` halves the steps (3e5) and K_pre with them (1.5e5 steps: 1.4e5 updates).
  chapter6-phi1: &ch6
    description: >-
      Phi1 = G[0,900](F[0,99] phi1 & F[0,99] phi2), l_STL = -40, SAC-Lagrangian (6.14)-(6.18): Case 1 (no
      pre-training) vs Case 2 (K_pre = 3e5 steps): reward, STL reward, kappa, success rate (Figs 6.5-6.8)
    label: SAC-Lagrangian
    figures: ['6.5', '6.6', '6.7', '6.8', '6.5-pid']
    system:
      name: stl-robot
      params:
        formula: "G[0,900] (F[0,99] (3.5 <= x <= 4.5 & 3.5 <= y <= 4.5) & F[0,99] (3.5 <= x <= 4.5 & 1.5 <= y <= 2.5))"
        mdp: tau-c
        preprocess: true
        beta: 100.0
        x0_low: [0.5, 0.5, -pi/2]
        x0_high: [2.5, 2.5, pi/2]
        stl_reward: exp
        episode_steps: 1000
    agent:
      algo: sac
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               alpha_lr: 3.0e-4, tau: 0.01, gamma: 0.99, target_entropy: -2.0, alpha0: 1.0, warmup_steps: 10000,
               learning_starts: 10000, l_stl: -40.0, kappa_lr: 1.0e-5, kappa0: 1.0, pretrain_updates: 290000}
    protocol: {steps: 600000, eval_every: 10000, eval_episodes: 100, eval_seed: 2023, checkpoint_every: 50000}
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
    variants:
      case1: {label: Case 1 (no pre-training), agent: {params: {pretrain_updates: 0}}}
      case2: {label: Case 2 (pre-trained to K_pre), figures: ['6.5', '6.6', '6.7', '6.8', '6.13', '6.14', '6.5-pid'],
              agent: {params: {pretrain_updates: 290000}}, profiles: &kpre {smoke: {agent: {params: {pretrain_updates: 250}}},
                                                                      quick: {agent: {params: {pretrain_updates: 140000}}}}}
    profiles:
      smoke: {protocol: {steps: 2000, eval_every: 1000, eval_episodes: 2, checkpoint_every: 1000}, seeds: [0],
              agent: {params: {warmup_steps: 1000, learning_starts: 1500}}}
      quick: {protocol: {steps: 300000}, seeds: [0, 1, 2]}
  chapter6-phi2:
    <<: *ch6
    description: >-
      Phi2 = F[0,450](G[0,49] phi1 | G[0,49] phi2), episodes of 500 steps, the normalised STL reward
      exp(beta 1(rho)) / exp(beta), l_STL = 35, SAC-Lagrangian Case 1 vs Case 2 (Figs 6.9-6.11)
    figures: ['6.9', '6.10', '6.11']
    system:
      name: stl-robot
      params:
        formula: "F[0,450] (G[0,49] (3.5 <= x <= 4.5 & 3.5 <= y <= 4.5) | G[0,49] (3.5 <= x <= 4.5 & 1.5 <= y <= 2.5))"
        mdp: tau-c
        preprocess: true
        beta: 100.0
        x0_low: [0.5, 0.5, -pi/2]
        x0_high: [2.5, 2.5, pi/2]
        stl_reward: normalised
        episode_steps: 500
    agent:
      algo: sac
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               alpha_lr: 3.0e-4, tau: 0.01, gamma: 0.99, target_entropy: -2.0, alpha0: 1.0, warmup_steps: 10000,
               learning_starts: 10000, l_stl: 35.0, kappa_lr: 1.0e-5, kappa0: 1.0, pretrain_updates: 290000}
    seeds: [5, 6, 7, 8, 9, 10, 11, 12, 13, 14]
    variants:
      case1: {label: Case 1 (no pre-training), agent: {params: {pretrain_updates: 0}}}
      case2: {label: Case 2 (pre-trained to K_pre), agent: {params: {pretrain_updates: 290000}}, profiles: *kpre}
    profiles:
      smoke: {protocol: {steps: 2000, eval_every: 1000, eval_episodes: 2, checkpoint_every: 1000}, seeds: [5],
              agent: {params: {warmup_steps: 1000, learning_starts: 1500}}}
      quick: {protocol: {steps: 300000}, seeds: [5, 6, 7]}
  chapter6-preprocess:
    <<: *ch6
    description: >-
      Phi1 Case 2, SAC-Lagrangian with pre-processing (5 inputs: the state and 2 flags) vs without (the window
      of 100 states, 300 inputs) (Fig. 6.12); `with` is chapter6-phi1's case2 run, copied
    figures: ['6.12']
    variants:
      with: {label: with pre-processing (5 inputs), system: {params: {preprocess: true}}, profiles: *kpre}
      without: {label: without pre-processing (300 inputs), system: {params: {preprocess: false}}, profiles: *kpre}
  chapter6-ddpg:
    <<: *ch6
    description: >-
      Phi1 Case 2 with DDPG-Lagrangian (6.7)-(6.11): OU noise (0.15, 0.3), actions clipped to [-1, 1]
      (Figs 6.13, 6.14)
    label: DDPG-Lagrangian
    figures: ['6.13', '6.14']
    agent:
      algo: ddpg
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               tau: 0.01, gamma: 0.99, noise: ou, noise_theta: 0.15, noise_sigma: 0.3, warmup_steps: 10000,
               learning_starts: 10000, l_stl: -40.0, kappa_lr: 1.0e-5, kappa0: 1.0, pretrain_updates: 290000}
    variants:
      case2: {label: Case 2 (pre-trained to K_pre), profiles: *kpre}
  chapter6-td3:
    <<: *ch6
    description: >-
      Phi1 Case 2 with TD3-Lagrangian: twin critics of both rewards, min(Q1, Q2) for the actor and kappa,
      target smoothing (0.2, 0.5) and actor delay 2 as Chapter 5 (Figs 6.13, 6.14)
    label: TD3-Lagrangian
    figures: ['6.13', '6.14']
    agent:
      algo: td3
      params: {hidden: [256, 256], batch_size: 64, replay_capacity: 100000, actor_lr: 3.0e-4, critic_lr: 3.0e-4,
               tau: 0.01, gamma: 0.99, noise: ou, noise_theta: 0.15, noise_sigma: 0.3, smoothing_sigma: 0.2,
               smoothing_clip: 0.5, policy_delay: 2, warmup_steps: 10000, learning_starts: 10000, l_stl: -40.0,
               kappa_lr: 1.0e-5, kappa0: 1.0, pretrain_updates: 290000}
    variants:
      case2: {label: Case 2 (pre-trained to K_pre), profiles: *kpre}
  chapter6-double-q:
    <<: *ch6
    description: >-
      Phi1 Case 2, SAC-Lagrangian with double Q (chapter6-phi1's case2, copied) vs a single critic per
      reward (Fig. 6.15)
    figures: ['6.15']
    variants:
      double-q: {label: double Q, agent: {params: {twin: true}}, profiles: *kpre}
      single-q: {label: without double Q, agent: {params: {twin: false}}, profiles: *kpre}
  chapter6-pid:
    <<: *ch6
    description: >-
      Beyond the dissertation: Phi1 Case 1 and Case 2 with kappa from the PID Lagrangian (Stooke, Achiam and
      Abbeel 2020): K_P = 0.05, K_I = 5e-6 per update, K_D = 0, beside the gradient update (Fig. 6.5-pid)
    label: SAC-Lagrangian, PID kappa
    figures: ['6.5-pid']
    variants:
      case1: {label: Case 1 (no pre-training), agent: {params: {pretrain_updates: 0, multiplier: pid}}}
      case2: {label: Case 2 (pre-trained to K_pre), agent: {params: {pretrain_updates: 290000, multiplier: pid}},
              profiles: *kpre}
