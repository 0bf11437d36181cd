//! Structural analysis: matching equations to unknowns and sorting them into blocks (BLT).
//!
//! - Matching: a maximum bipartite matching between equations and the unknowns they contain,
//!   by augmenting paths (Kuhn's algorithm, O(E·V); the models are small). A model with more
//!   or fewer equations than unknowns, or whose matching is not perfect, is structurally
//!   singular; the error names what could not be matched.
//! - Sorting: with each equation solving its matched unknown, an equation depends on the
//!   equations that solve the unknowns it uses. Tarjan's strongly connected components
//!   (R. Tarjan, "Depth-first search and linear graph algorithms", SIAM J. Comput. 1 (1972)
//!   146–160) of that graph are the blocks; Tarjan emits every component after the components
//!   it depends on, which is the evaluation order. A block of more than one equation is an
//!   algebraic loop, solved simultaneously.

/// One block of the sorted system: equations solved together for their unknowns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    pub equations: Vec<usize>,
    /// The unknowns, in the order of `equations` (unknown `i` is matched to equation `i`).
    pub unknowns: Vec<usize>,
}

/// Why a system cannot be sorted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StructuralError {
    /// Equation and unknown counts differ.
    Count { equations: usize, unknowns: usize },
    /// No perfect matching: these equations and unknowns are left over.
    Singular { equations: Vec<usize>, unknowns: Vec<usize> },
}

/// `incidence[e]` lists the unknowns (numbered `0..n_unknowns`) equation `e` contains.
pub fn sort(incidence: &[Vec<usize>], n_unknowns: usize) -> Result<Vec<Block>, StructuralError> {
    sort_with(incidence, incidence, n_unknowns)
}

/// [`sort`] where equation `e` may be matched only to one of `candidates[e]` (a subset of
/// `incidence[e]`): an assignment `v := …` only to `v`, say. The order still follows every
/// unknown an equation contains.
pub fn sort_with(incidence: &[Vec<usize>], candidates: &[Vec<usize>], n_unknowns: usize) -> Result<Vec<Block>, StructuralError> {
    let n = incidence.len();
    if n != n_unknowns {
        return Err(StructuralError::Count { equations: n, unknowns: n_unknowns });
    }
    let matched = matching(candidates, n_unknowns)?;
    // equation → unknown, and unknown → equation.
    let mut solver = vec![usize::MAX; n_unknowns];
    for (e, &u) in matched.iter().enumerate() {
        solver[u] = e;
    }
    let dependencies: Vec<Vec<usize>> =
        incidence.iter().enumerate().map(|(e, us)| us.iter().map(|&u| solver[u]).filter(|&d| d != e).collect()).collect();
    Ok(tarjan(&dependencies)
        .into_iter()
        .map(|mut equations| {
            equations.sort_unstable();
            let unknowns = equations.iter().map(|&e| matched[e]).collect();
            Block { equations, unknowns }
        })
        .collect())
}

/// A perfect matching equation → unknown, or the unmatched equations and unknowns.
fn matching(incidence: &[Vec<usize>], n_unknowns: usize) -> Result<Vec<usize>, StructuralError> {
    let mut owner = vec![usize::MAX; n_unknowns]; // unknown → equation
    fn augment(e: usize, incidence: &[Vec<usize>], owner: &mut [usize], seen: &mut [bool]) -> bool {
        for &u in &incidence[e] {
            if !seen[u] {
                seen[u] = true;
                if owner[u] == usize::MAX || augment(owner[u], incidence, owner, seen) {
                    owner[u] = e;
                    return true;
                }
            }
        }
        false
    }
    let mut unmatched = Vec::new();
    for e in 0..incidence.len() {
        let mut seen = vec![false; n_unknowns];
        if !augment(e, incidence, &mut owner, &mut seen) {
            unmatched.push(e);
        }
    }
    if !unmatched.is_empty() {
        let unknowns = (0..n_unknowns).filter(|&u| owner[u] == usize::MAX).collect();
        return Err(StructuralError::Singular { equations: unmatched, unknowns });
    }
    let mut matched = vec![0; incidence.len()];
    for (u, &e) in owner.iter().enumerate() {
        matched[e] = u;
    }
    Ok(matched)
}

/// Strongly connected components, each emitted after those it depends on (iterative, so deep
/// chains cannot overflow the stack).
fn tarjan(dependencies: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let n = dependencies.len();
    let (mut index, mut low, mut on_stack) = (vec![usize::MAX; n], vec![0; n], vec![false; n]);
    let (mut stack, mut components, mut next) = (Vec::new(), Vec::new(), 0);
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        let mut work = vec![(root, 0usize)];
        while let Some(&mut (v, ref mut child)) = work.last_mut() {
            if *child == 0 {
                index[v] = next;
                low[v] = next;
                next += 1;
                stack.push(v);
                on_stack[v] = true;
            }
            if let Some(&w) = dependencies[v].get(*child) {
                *child += 1;
                if index[w] == usize::MAX {
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            work.pop();
            if let Some(&(parent, _)) = work.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut component = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    component.push(w);
                    if w == v {
                        break;
                    }
                }
                components.push(component);
            }
        }
    }
    components
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_sorts_into_dependency_order() {
        // e0: u0 + u1 = 0, e1: u1 = 1, e2: u2 = u0.
        let blocks = sort(&[vec![0, 1], vec![1], vec![2, 0]], 3).unwrap();
        let order: Vec<usize> = blocks.iter().map(|b| b.equations[0]).collect();
        assert_eq!(order, vec![1, 0, 2]);
        assert!(blocks.iter().all(|b| b.equations.len() == 1));
        assert_eq!(blocks[1].unknowns, vec![0]);
    }

    #[test]
    fn an_algebraic_loop_is_one_block() {
        // e0: u0 = u1 + 1, e1: u1 = 2·u0, e2: u2 = u1.
        let blocks = sort(&[vec![0, 1], vec![1, 0], vec![2, 1]], 3).unwrap();
        assert_eq!(blocks.len(), 2);
        assert_eq!(blocks[0].equations, vec![0, 1]);
        assert_eq!(blocks[1].equations, vec![2]);
    }

    #[test]
    fn singular_systems_name_the_leftovers() {
        assert_eq!(sort(&[vec![0], vec![0]], 1), Err(StructuralError::Count { equations: 2, unknowns: 1 }));
        // Two equations in u0 only, none in u1.
        assert_eq!(
            sort(&[vec![0], vec![0]], 2),
            Err(StructuralError::Singular { equations: vec![1], unknowns: vec![1] })
        );
    }

    #[test]
    fn matching_needs_augmenting_paths() {
        // e0 can take u0 or u1, e1 only u0: a greedy choice of u0 for e0 must be undone.
        let blocks = sort(&[vec![0, 1], vec![0]], 2).unwrap();
        let e0 = blocks.iter().find(|b| b.equations == vec![0]).unwrap();
        assert_eq!(e0.unknowns, vec![1]);
    }

    #[test]
    fn long_chains_do_not_overflow() {
        let n = 200_000;
        let incidence: Vec<Vec<usize>> = (0..n).map(|i| if i == 0 { vec![0] } else { vec![i, i - 1] }).collect();
        let blocks = sort(&incidence, n).unwrap();
        assert_eq!(blocks.len(), n);
        assert_eq!(blocks[0].equations, vec![0]);
        assert_eq!(blocks[n - 1].equations, vec![n - 1]);
    }
}
