# Property campaigns past one machine: a matrix of N shards, each a
# disjoint set of rapidcheck seeds (scripts/campaign.py --shard I/N), and a
# merge job that adds their results (scripts/campaign.py --merge). The same
# commands run on one machine: see docs/campaigns.md, "Sharded campaigns".
name: property-campaign
on:
  workflow_dispatch:
    inputs:
      minutes: {description: "minutes per shard", default: "60"}
      seed: {description: "first seed", default: "1"}
  schedule:
    - cron: "17 3 * * 0"   # weekly
jobs:
  shard:
    runs-on: ubuntu-latest
    container: debian:bookworm
    strategy:
      fail-fast: false
      matrix:
        shard: [0, 1, 2, 3, 4, 5, 6, 7]
    steps:
      - run: apt-get update && apt-get install -y git sudo
      - uses: actions/checkout@v4
      - run: bash scripts/setup.sh
      - run: >
          python3 scripts/campaign.py --minutes "${{ github.event.inputs.minutes || '60' }}"
          --seed "${{ github.event.inputs.seed || '1' }}" --shard "${{ matrix.shard }}/8"
          --json "campaign-shard-${{ matrix.shard }}.json" --out-dir "campaign-shard-${{ matrix.shard }}"
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: campaign-shard-${{ matrix.shard }}
          path: campaign-shard-${{ matrix.shard }}*
  merge:
    needs: shard
    if: always()
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - run: apt-get update && apt-get install -y git python3
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with: {path: shards}
      - run: python3 scripts/campaign.py --merge shards/*/campaign-shard-*.json --json campaign.json
      - uses: actions/upload-artifact@v4
        with: {name: campaign, path: campaign.json}
