description: still water, as the paper's trials 1-3
current: {north_mps: 0.0, east_mps: 0.0}
waves: {enabled: false}
